// Marching-squares contour extraction on a Field2D and simple set-distance / export helpers.
// Plain C++ header: CGAL is used only inside contour.cpp.
#pragma once

#include <string>
#include <vector>

#include "plots/field.h"

namespace frdp::plots {

// A closed ring; the closing edge back[-1] -> front is implicit (the first vertex is not repeated).
struct Ring {
  std::vector<Point2> pts;
};

// A polygon with holes.  Outer ring counter-clockwise, holes clockwise (so the region is always
// on the left of the ring's direction).  area = |outer| - sum |hole|; perimeter = total length of
// all rings, including any stretch that runs along the domain edge.
struct Region {
  Ring outer;
  std::vector<Ring> holes;
  double area = 0.0;
  double perimeter = 0.0;
};

// The region {v > level} (strict) or {v >= level} (non-strict) as polygons with holes.
//
// Marching squares on the node grid: a node is "inside" iff v > level (strict) or v >= level
// (non-strict); NaN is always outside.  On every cell edge joining an inside and an outside node
// the boundary crosses at the linear-interpolation point, clamped to the open interval
// [kEdgeEps, 1 - kEdgeEps] of the edge, so a node with v == level sits just inside (>=) or just
// outside (>) the region and an F == 0 plateau is a region for >= 0 and none for > 0.
// Saddle cells are resolved by the asymptotic decider (the bilinear interpolant's saddle value
// classified with the same inside rule), which is consistent because it only depends on the cell.
// Regions touching the domain edge are closed along the edge (collinear edge vertices dropped).
// Rings are assembled, oriented and nested with CGAL's exact-predicates kernel.
// Regions are sorted by decreasing area.  Throws std::invalid_argument on a malformed field.
std::vector<Region> SuperlevelRegions(const Field2D& f, double level, bool strict);

// Fraction of a cell edge by which a crossing is kept away from the edge's end nodes.
inline constexpr double kEdgeEps = 1e-6;

// Polylines of {v = level}: interior crossings only (no stretches along the domain edge).  Uses
// the non-strict (>=) inside rule and the same crossing points as SuperlevelRegions(f, level,
// false).  Curves ending on the domain edge are open; closed curves repeat their first point at
// the end.  Each curve keeps {v >= level} on its left.
std::vector<std::vector<Point2>> LevelCurves(const Field2D& f, double level);

// All rings of the regions as explicitly closed polylines (first point repeated at the end).
std::vector<std::vector<Point2>> RegionBoundaries(const std::vector<Region>& regions);

double TotalArea(const std::vector<Region>& regions);

// Symmetric Hausdorff distance between the point sets covered by two sets of polylines (a
// single-point polyline is a point).  Each polyline of one set is sampled with spacing at most
// `step` and every sample's exact distance to the other set's segments is taken, so the result
// is within step/2 below the true value.  step <= 0 means 1e-4 of the bounding-box diagonal of
// both sets.  Returns 0 if both sets are empty and +inf if exactly one is.
double HausdorffDistance(const std::vector<std::vector<Point2>>& a,
                         const std::vector<std::vector<Point2>>& b, double step = 0.0);

// [{"outer":[[x,y],...],"holes":[[[x,y],...],...],"area":a,"perimeter":p}, ...]
std::string RegionsToJson(const std::vector<Region>& regions);
// Header "region,ring,vertex,x,y"; ring 0 is the outer ring, 1.. the holes.
std::string RegionsToCsv(const std::vector<Region>& regions);

}  // namespace frdp::plots
