namespace artisan { void modeling_placeholder_to_remove(); }
