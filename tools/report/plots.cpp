#include "report/plots.hpp"
