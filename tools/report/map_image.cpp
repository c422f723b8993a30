#include "report/map_image.hpp"
