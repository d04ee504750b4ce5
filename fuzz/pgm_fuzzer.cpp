// Fuzzes the PGM label-image reader (artisan::readPgmFromMemory, behind readPgm and `artisan
// eval --labels`): any bytes either give an image of the claimed size or throw artisan::Error.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "artisan/common/error.h"
#include "artisan/common/pgm.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const artisan::Pgm16 pgm = artisan::readPgmFromMemory(bytes, "fuzz.pgm");
    ARTISAN_DEMAND(pgm.width >= 1 && pgm.height >= 1);
    ARTISAN_DEMAND(pgm.values.size() == static_cast<std::size_t>(pgm.width) * pgm.height);
    ARTISAN_DEMAND(pgm.values.size() <= size);
  } catch (const artisan::Error&) {
    // Bad input, reported as it should be.
  }
  return 0;
}
