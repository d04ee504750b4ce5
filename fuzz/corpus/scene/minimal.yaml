format: artisan-scene
version: 1
