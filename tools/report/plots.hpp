#pragma once
// Plots for reports (trajectories, error over time), drawn with OpenCV, written as PNG.
// (OpenCV headers stay out of this header.)
