// The assignment's k-d tree: a bulk build that splits each node's box in
// the middle of its longest axis, keeping triangles that lie in both halves
// at the node, and a recursive search for the nearest triangle.
//
// The interface is exactly the one the course's ray tracer expects, so this
// file and kdtree.cc drop into the course's program unchanged.
#ifndef CLASSIC_KDTREE_H
#define CLASSIC_KDTREE_H

#include "math.h"
#include "triangle.h"

#include <cmath>
#include <vector>

class BoundingBox {
public:
  Vector<FLOAT, 3> min;
  Vector<FLOAT, 3> max;

  BoundingBox() {}
  BoundingBox(const Vector<FLOAT, 3>& min, const Vector<FLOAT, 3>& max)
      : min(min), max(max) {}

  // Each coordinate lies in the closed interval [min, max] of its axis.
  bool contains(const Vector<FLOAT, 3>& point) const;

  // Splits this box in the middle of its longest axis (the first of equally
  // long axes) into a left (lower) and a right (upper) half.
  void split(BoundingBox& left, BoundingBox& right) const;

  // A triangle is contained when at least one of its vertices is.
  bool contains(Triangle<FLOAT>* triangle) const;

  // The slab test: does the ray eye + t * direction, t >= 0, meet the box?
  bool intersects(const Vector<FLOAT, 3>& eye,
                  const Vector<FLOAT, 3>& direction) const;
};

class KDTree {
public:
  // A node with fewer triangles to insert than this becomes a leaf.
  static const unsigned MAX_TRIANGLES_PER_LEAF = 16;

  BoundingBox box;
  std::vector<Triangle<FLOAT>*> triangles;
  KDTree* left;
  KDTree* right;

  KDTree() : left(0), right(0) {}
  ~KDTree() {
    delete left;
    delete right;
  }

  // Builds the tree for all triangles at once and returns its root.
  static KDTree* buildTree(std::vector<Triangle<FLOAT>*>& triangles);

  // Finds the nearest triangle the ray hits closer than minimum_t; on
  // success sets nearest, its ray parameter t and barycentrics u, v.
  bool hasNearestTriangle(const Vector<FLOAT, 3>& eye,
                          const Vector<FLOAT, 3>& direction,
                          Triangle<FLOAT>*& nearest,
                          FLOAT& t, FLOAT& u, FLOAT& v,
                          FLOAT minimum_t = INFINITY);

private:
  // Builds the subtree below tree, whose box is already set.
  KDTree* buildTree(KDTree* tree, std::vector<Triangle<FLOAT>*>& triangles);

  KDTree(const KDTree&);
  KDTree& operator=(const KDTree&);
};

#endif
