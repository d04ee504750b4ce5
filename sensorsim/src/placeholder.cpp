namespace artisan { void sensorsim_placeholder_to_remove(); }
