// Placeholder translation unit so the target exists before its sources land; delete when
// the module has real sources.
namespace artisan::sensorsim {}
