namespace artisan { void twin_placeholder_to_remove(); }
