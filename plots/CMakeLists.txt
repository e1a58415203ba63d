# Contours (CGAL, confined to contour.cpp) and SVG figures.
