namespace artisan { void scenes_placeholder_to_remove(); }
