#include "kdtree.h"

#include <algorithm>
#include <limits>

bool BoundingBox::contains(const Vector<FLOAT, 3>& point) const {
  for (unsigned axis = 0; axis < 3; ++axis) {
    if (!(min[axis] <= point[axis] && point[axis] <= max[axis])) return false;
  }
  return true;
}

void BoundingBox::split(BoundingBox& left, BoundingBox& right) const {
  unsigned longest = 0;
  for (unsigned axis = 1; axis < 3; ++axis) {
    if (max[axis] - min[axis] > max[longest] - min[longest]) longest = axis;
  }
  FLOAT middle = (min[longest] + max[longest]) / 2;
  left = *this;
  right = *this;
  left.max[longest] = middle;
  right.min[longest] = middle;
}

bool BoundingBox::contains(Triangle<FLOAT>* triangle) const {
  return contains(triangle->p0) || contains(triangle->p1) ||
         contains(triangle->p2);
}

bool BoundingBox::intersects(const Vector<FLOAT, 3>& eye,
                             const Vector<FLOAT, 3>& direction) const {
  // A few units in the last place of slack keep rounding from losing rays
  // that graze the box; a false positive only costs a few tests.
  const FLOAT slack = 1 + 4 * std::numeric_limits<FLOAT>::epsilon();
  FLOAT t_near = 0;
  FLOAT t_far = INFINITY;
  for (unsigned axis = 0; axis < 3; ++axis) {
    if (direction[axis] == 0) {
      // Parallel to this slab: inside it or never.
      if (!(min[axis] <= eye[axis] && eye[axis] <= max[axis])) return false;
      continue;
    }
    FLOAT t_min = (min[axis] - eye[axis]) / direction[axis];
    FLOAT t_max = (max[axis] - eye[axis]) / direction[axis];
    if (t_min > t_max) std::swap(t_min, t_max);
    t_near = std::max(t_near, t_min);
    t_far = std::min(t_far, t_max * slack);
    if (!(t_near <= t_far)) return false;
  }
  return true;
}

KDTree* KDTree::buildTree(std::vector<Triangle<FLOAT>*>& triangles) {
  KDTree* root = new KDTree();
  root->box.min = Vector<FLOAT, 3>(INFINITY, INFINITY, INFINITY);
  root->box.max = Vector<FLOAT, 3>(-INFINITY, -INFINITY, -INFINITY);
  for (size_t i = 0; i < triangles.size(); ++i) {
    const Vector<FLOAT, 3>* vertices[3] = {
        &triangles[i]->p0, &triangles[i]->p1, &triangles[i]->p2};
    for (unsigned k = 0; k < 3; ++k) {
      for (unsigned axis = 0; axis < 3; ++axis) {
        // Written so that NaN coordinates never enter the box.
        if ((*vertices[k])[axis] < root->box.min[axis])
          root->box.min[axis] = (*vertices[k])[axis];
        if ((*vertices[k])[axis] > root->box.max[axis])
          root->box.max[axis] = (*vertices[k])[axis];
      }
    }
  }
  return root->buildTree(root, triangles);
}

KDTree* KDTree::buildTree(KDTree* tree,
                          std::vector<Triangle<FLOAT>*>& triangles) {
  if (triangles.size() < MAX_TRIANGLES_PER_LEAF) {
    tree->triangles = triangles;
    return tree;
  }
  BoundingBox left_box, right_box;
  tree->box.split(left_box, right_box);
  // Once rounding leaves a half as large as the whole (a box only a few
  // floating-point steps wide, or infinite), splitting makes no progress:
  // the node stays a leaf, which bounds the depth on degenerate input.
  bool left_smaller = false, right_larger_min = false;
  for (unsigned axis = 0; axis < 3; ++axis) {
    left_smaller = left_smaller || left_box.max[axis] < tree->box.max[axis];
    right_larger_min =
        right_larger_min || right_box.min[axis] > tree->box.min[axis];
  }
  if (!left_smaller || !right_larger_min) {
    tree->triangles = triangles;
    return tree;
  }
  std::vector<Triangle<FLOAT>*> left_triangles, right_triangles;
  for (size_t i = 0; i < triangles.size(); ++i) {
    bool in_left = left_box.contains(triangles[i]);
    bool in_right = right_box.contains(triangles[i]);
    if (in_left && !in_right) {
      left_triangles.push_back(triangles[i]);
    } else if (in_right && !in_left) {
      right_triangles.push_back(triangles[i]);
    } else {
      // In both halves, or (with NaN coordinates) in neither.
      tree->triangles.push_back(triangles[i]);
    }
  }
  if (!left_triangles.empty()) {
    tree->left = new KDTree();
    tree->left->box = left_box;
    buildTree(tree->left, left_triangles);
  }
  if (!right_triangles.empty()) {
    tree->right = new KDTree();
    tree->right->box = right_box;
    buildTree(tree->right, right_triangles);
  }
  return tree;
}

bool KDTree::hasNearestTriangle(const Vector<FLOAT, 3>& eye,
                                const Vector<FLOAT, 3>& direction,
                                Triangle<FLOAT>*& nearest,
                                FLOAT& t, FLOAT& u, FLOAT& v,
                                FLOAT minimum_t) {
  if (!box.intersects(eye, direction)) return false;
  bool found = false;
  KDTree* children[2] = {left, right};
  for (unsigned i = 0; i < 2; ++i) {
    if (children[i] != 0 &&
        children[i]->hasNearestTriangle(eye, direction, nearest, t, u, v,
                                        minimum_t)) {
      found = true;
      minimum_t = t;
    }
  }
  for (size_t i = 0; i < triangles.size(); ++i) {
    FLOAT t_i, u_i, v_i;
    if (triangles[i]->intersects(eye, direction, t_i, u_i, v_i, minimum_t)) {
      found = true;
      minimum_t = t = t_i;
      nearest = triangles[i];
      u = u_i;
      v = v_i;
    }
  }
  return found;
}
