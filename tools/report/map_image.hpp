#pragma once
// Pictures of maps: an occupancy image with trajectories drawn over it, as PNG.
// (Implemented with OpenCV; OpenCV headers stay out of this header.)
