namespace artisan { void planning_placeholder_to_remove(); }
