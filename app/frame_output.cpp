// Headless PNG frames and movies of a run (OSMesa).
#include "render/draw_list.h"
