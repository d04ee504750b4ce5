#include "artisan/twin/world_model.h"
