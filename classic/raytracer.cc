// The course's ray tracer: reads a triangle mesh from an OBJ file, traces
// one primary ray per pixel with the course's camera, shades the nearest hit
// with one point light and hard shadows, and writes the image as PPM (to
// standard output) and BMP. At the end it prints the statistics.
//
// Build (the assignment's command lines):
//   g++ -Wall -pedantic -std=c++11 -march=native -mfpmath=sse -msse -O3
//       -D OPTIMIZED_INTERSECTS [-D USE_KDTREE] raytracer.cc statistics.cc kdtree.cc
// Without -D USE_KDTREE every ray tests every triangle (brute force); with
// it, primary rays search the k-d tree. Shadow rays always use the
// brute-force any-hit loop, as in the course.

#include "kdtree.h"
#include "math.h"
#include "statistics.h"
#include "triangle.h"

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

typedef Vector<FLOAT, 3> Vec;

namespace {

// Larger images are refused rather than attempted: 16384 x 16384 pixels
// already take 768 MiB.
const long MAX_IMAGE_SIDE = 16384;

struct Options {
  std::string file;
  long width;
  long height;
  bool ppm;
  std::string bmp_file;
  bool reverse;

  Options()
      : file("teapot.obj"), width(256), height(256), ppm(true),
        bmp_file("output.bmp"), reverse(false) {}
};

// The scene as read from the file, with the counts the program reports.
struct Scene {
  std::vector<Triangle<FLOAT> > triangles;
  size_t vertices;
  size_t normals;
};

// An error in the input that ends the program with one line on stderr.
class InputError : public std::runtime_error {
public:
  explicit InputError(const std::string& message)
      : std::runtime_error(message) {}
};

std::string located(const std::string& file, size_t line,
                    const std::string& message) {
  std::ostringstream out;
  out << file << ":" << line << ": " << message;
  return out.str();
}

void printUsage(std::ostream& out) {
  out << "usage: raytracer [--file FILE] [--width W] [--height H] [--no_ppm]"
         " [-o FILE] [-r] [--help]\n"
         "  --file FILE   OBJ scene (default teapot.obj)\n"
         "  --width W     image width in pixels (default 256)\n"
         "  --height H    image height in pixels (default 256)\n"
         "  --no_ppm      do not write the PPM image to standard output\n"
         "  -o FILE       BMP output file (default output.bmp)\n"
         "  -r            reverse the vertex order of the faces\n"
         "  --help        show this help\n";
}

long parseImageSide(const std::string& option, const std::string& text) {
  errno = 0;
  char* end = 0;
  long value = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || value <= 0) {
    throw InputError(option + " needs a positive whole number, not '" +
                     text + "'");
  }
  if (value > MAX_IMAGE_SIDE) {
    std::ostringstream out;
    out << option << " " << value << " is too large (at most "
        << MAX_IMAGE_SIDE << ")";
    throw InputError(out.str());
  }
  return value;
}

// Returns false when --help was given.
bool parseArguments(int argc, char** argv, Options& options) {
  for (int i = 1; i < argc; ++i) {
    std::string argument = argv[i];
    bool takes_value = argument == "--file" || argument == "--width" ||
                       argument == "--height" || argument == "-o";
    if (takes_value && i + 1 >= argc) {
      throw InputError(argument + " needs a value");
    }
    if (argument == "--help") {
      return false;
    } else if (argument == "--file") {
      options.file = argv[++i];
    } else if (argument == "--width") {
      options.width = parseImageSide(argument, argv[++i]);
    } else if (argument == "--height") {
      options.height = parseImageSide(argument, argv[++i]);
    } else if (argument == "-o") {
      options.bmp_file = argv[++i];
    } else if (argument == "--no_ppm") {
      options.ppm = false;
    } else if (argument == "-r") {
      options.reverse = true;
    } else {
      throw InputError("unknown option '" + argument + "' (try --help)");
    }
  }
  return true;
}

FLOAT parseCoordinate(const std::string& token, const std::string& where) {
  char* end = 0;
  double value = std::strtod(token.c_str(), &end);
  if (token.empty() || *end != '\0') {
    throw InputError(where + "malformed number '" + token + "'");
  }
  return static_cast<FLOAT>(value);
}

Vec parseVector(std::istringstream& fields, const std::string& where) {
  Vec result;
  for (unsigned axis = 0; axis < 3; ++axis) {
    std::string token;
    if (!(fields >> token)) {
      throw InputError(where + "expected three coordinates");
    }
    result[axis] = parseCoordinate(token, where);
  }
  return result;
}

// Turns a 1-based (or, counting back from the last one, negative) OBJ
// index into a 0-based one, checking it against the count read so far.
size_t parseIndex(const std::string& text, size_t count, const char* what,
                  const std::string& where) {
  errno = 0;
  char* end = 0;
  long index = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0) {
    throw InputError(where + "malformed " + what + " index '" + text + "'");
  }
  long resolved = index < 0 ? static_cast<long>(count) + index : index - 1;
  if (index == 0 || resolved < 0 || resolved >= static_cast<long>(count)) {
    std::ostringstream out;
    out << where << what << " index " << index << " is out of range (1.."
        << count << ")";
    throw InputError(out.str());
  }
  return static_cast<size_t>(resolved);
}

// One corner of a face: "v", "v/t", "v//n" or "v/t/n".
void parseCorner(const std::string& token, size_t vertices, size_t normals,
                 const std::string& where, size_t& vertex, long& normal) {
  size_t first_slash = token.find('/');
  vertex = parseIndex(token.substr(0, first_slash), vertices, "vertex", where);
  normal = -1;
  if (first_slash == std::string::npos) return;
  size_t second_slash = token.find('/', first_slash + 1);
  if (second_slash == std::string::npos) return;
  normal = static_cast<long>(
      parseIndex(token.substr(second_slash + 1), normals, "normal", where));
}

Triangle<FLOAT> makeTriangle(const std::vector<Vec>& positions,
                             const std::vector<Vec>& normals,
                             const size_t vertex[3], const long normal[3]) {
  Vec p[3], n[3];
  bool has_normals = true;
  for (unsigned k = 0; k < 3; ++k) {
    p[k] = positions[vertex[k]];
    if (normal[k] < 0) {
      has_normals = false;
    } else {
      n[k] = normals[static_cast<size_t>(normal[k])];
    }
  }
  if (!has_normals) {
    // Without vertex normals the face is shaded flat.
    Vec face = cross(p[1] - p[0], p[2] - p[0]);
    if (face.squaredLength() > 0) face = face.normalized();
    n[0] = n[1] = n[2] = face;
  }
  return Triangle<FLOAT>(p[0], p[1], p[2], n[0], n[1], n[2]);
}

void parseFace(std::istringstream& fields, const std::vector<Vec>& positions,
               const std::vector<Vec>& normals, bool reverse,
               const std::string& where, Scene& scene) {
  std::vector<std::string> corners;
  std::string token;
  while (fields >> token) corners.push_back(token);
  if (corners.size() != 3) {
    std::ostringstream out;
    out << where << "face with " << corners.size()
        << " vertices (only triangles are supported)";
    throw InputError(out.str());
  }
  size_t vertex[3];
  long normal[3];
  for (unsigned k = 0; k < 3; ++k) {
    parseCorner(corners[k], positions.size(), normals.size(), where,
                vertex[k], normal[k]);
  }
  if (reverse) {
    std::swap(vertex[1], vertex[2]);
    std::swap(normal[1], normal[2]);
  }
  scene.triangles.push_back(makeTriangle(positions, normals, vertex, normal));
}

Scene readObj(const std::string& file, bool reverse) {
  std::ifstream in(file.c_str());
  if (!in) throw InputError(file + ": cannot open file for reading");
  Scene scene;
  std::vector<Vec> positions, normals;
  std::string line;
  size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    std::istringstream fields(line);
    std::string keyword;
    if (!(fields >> keyword)) continue;
    std::string where = located(file, line_number, "");
    if (keyword == "v") {
      positions.push_back(parseVector(fields, where));
    } else if (keyword == "vn") {
      normals.push_back(parseVector(fields, where));
    } else if (keyword == "f") {
      parseFace(fields, positions, normals, reverse, where, scene);
    }
    // Comments, texture coordinates, groups and materials are ignored.
  }
  if (in.bad()) throw InputError(file + ": read error");
  if (scene.triangles.empty()) throw InputError(file + ": no triangles");
  scene.vertices = positions.size();
  scene.normals = normals.size();
  return scene;
}

// The course's camera: the eye looks through a view plane whose upper-left
// corner is centre - right + up; pixel (x, y) is sampled at its corner.
class Camera {
public:
  Camera(long width, long height)
      : eye(0.05, 1.0, 200), centre(0.05, 1.0, 100), up(0, 1.6, 0),
        right(1.6, 0, 0) {
    upper_left = centre - right + up;
    right_step = right.normalized() * (2 * right.length() / width);
    down_step = (up * -1).normalized() * (2 * up.length() / height);
  }

  Vec eye;

  Vec direction(long x, long y) const {
    return upper_left + right_step * static_cast<FLOAT>(x) +
           down_step * static_cast<FLOAT>(y) - eye;
  }

private:
  Vec centre, up, right;
  Vec upper_left, right_step, down_step;
};

#ifndef USE_KDTREE
// The nearest triangle the ray hits: every triangle, in file order.
bool bruteForceNearest(const std::vector<Triangle<FLOAT> >& triangles,
                       const Vec& origin, const Vec& direction,
                       const Triangle<FLOAT>*& nearest,
                       FLOAT& t, FLOAT& u, FLOAT& v) {
  FLOAT minimum_t = INFINITY;
  bool found = false;
  for (size_t i = 0; i < triangles.size(); ++i) {
    FLOAT t_i, u_i, v_i;
#ifdef OPTIMIZED_INTERSECTS
    bool hit = triangles[i].intersects(origin, direction, t_i, u_i, v_i,
                                       minimum_t);
#else
    bool hit = triangles[i].intersects(origin, direction, t_i, u_i, v_i) &&
               t_i < minimum_t;
#endif
    if (hit) {
      found = true;
      minimum_t = t = t_i;
      u = u_i;
      v = v_i;
      nearest = &triangles[i];
    }
  }
  return found;
}
#endif

// Any triangle in the ray's way: the brute-force loop in any-hit mode,
// returning at the first triangle that reports a hit.
bool bruteForceAnyHit(const std::vector<Triangle<FLOAT> >& triangles,
                      const Vec& origin, const Vec& direction) {
  for (size_t i = 0; i < triangles.size(); ++i) {
    FLOAT t, u, v;
#ifdef OPTIMIZED_INTERSECTS
    if (triangles[i].intersects(origin, direction, t, u, v, INFINITY))
      return true;
#else
    if (triangles[i].intersects(origin, direction, t, u, v)) return true;
#endif
  }
  return false;
}

// The course's scene: one white point light, one material.
const FLOAT AMBIENT = 0.3;
const FLOAT DIFFUSE = 0.7;

Vec shade(const std::vector<Triangle<FLOAT> >& triangles, const Vec& eye,
          const Vec& direction, const Triangle<FLOAT>& hit_triangle,
          FLOAT t, FLOAT u, FLOAT v) {
  const Vec light(500, 500, 1000);
  const Vec material(1.0, 0.7, 0.8);
  Vec hit = eye + direction * t;
  Vec shadow_origin = eye + direction * (FLOAT(0.9999) * t);
  FLOAT intensity = AMBIENT;
  if (!bruteForceAnyHit(triangles, shadow_origin, light - shadow_origin)) {
    Vec normal = hit_triangle.interpolatedNormal(u, v).normalized();
    FLOAT cosine = normal.dot((light - hit).normalized());
    intensity += DIFFUSE * std::max(FLOAT(0), cosine);
  }
  return material * intensity;
}

// An RGB image, row by row from the top, one byte per channel.
struct Image {
  long width;
  long height;
  std::vector<unsigned char> rgb;

  Image(long w, long h)
      : width(w), height(h), rgb(static_cast<size_t>(w * h * 3), 0) {}

  void set(long x, long y, const Vec& colour) {
    for (unsigned c = 0; c < 3; ++c) {
      FLOAT clamped = std::min(FLOAT(1), std::max(FLOAT(0), colour[c]));
      rgb[static_cast<size_t>((y * width + x) * 3 + c)] =
          static_cast<unsigned char>(clamped * 255 + FLOAT(0.5));
    }
  }
};

// Traces every pixel, column by column, as the course does.
Image render(const Scene& scene, long width, long height) {
  Image image(width, height);
  Camera camera(width, height);
#ifdef USE_KDTREE
  std::vector<Triangle<FLOAT>*> pointers;
  for (size_t i = 0; i < scene.triangles.size(); ++i) {
    pointers.push_back(const_cast<Triangle<FLOAT>*>(&scene.triangles[i]));
  }
  KDTree* tree = KDTree::buildTree(pointers);
#endif
  for (long x = 0; x < width; ++x) {
    for (long y = 0; y < height; ++y) {
      Vec direction = camera.direction(x, y);
      FLOAT t = 0, u = 0, v = 0;
#ifdef USE_KDTREE
      Triangle<FLOAT>* nearest = 0;
      bool hit = tree->hasNearestTriangle(camera.eye, direction, nearest, t,
                                          u, v);
#else
      const Triangle<FLOAT>* nearest = 0;
      bool hit = bruteForceNearest(scene.triangles, camera.eye, direction,
                                   nearest, t, u, v);
#endif
      if (hit) {
        image.set(x, y, shade(scene.triangles, camera.eye, direction,
                              *nearest, t, u, v));
      }
    }
  }
#ifdef USE_KDTREE
  delete tree;
#endif
  return image;
}

void putLittleEndian(std::string& out, unsigned long value, unsigned bytes) {
  for (unsigned i = 0; i < bytes; ++i) {
    out += static_cast<char>((value >> (8 * i)) & 0xff);
  }
}

// A 24-bit uncompressed BMP: rows bottom-up, BGR, padded to four bytes.
std::string encodeBmp(const Image& image) {
  unsigned long row_bytes = (static_cast<unsigned long>(image.width) * 3 + 3)
                            & ~3ul;
  unsigned long pixel_bytes = row_bytes * static_cast<unsigned long>(
                                              image.height);
  std::string out = "BM";
  putLittleEndian(out, 54 + pixel_bytes, 4);
  putLittleEndian(out, 0, 4);
  putLittleEndian(out, 54, 4);
  putLittleEndian(out, 40, 4);
  putLittleEndian(out, static_cast<unsigned long>(image.width), 4);
  putLittleEndian(out, static_cast<unsigned long>(image.height), 4);
  putLittleEndian(out, 1, 2);
  putLittleEndian(out, 24, 2);
  putLittleEndian(out, 0, 4);
  putLittleEndian(out, pixel_bytes, 4);
  putLittleEndian(out, 2835, 4);  // 72 dots per inch
  putLittleEndian(out, 2835, 4);
  putLittleEndian(out, 0, 4);
  putLittleEndian(out, 0, 4);
  for (long y = image.height - 1; y >= 0; --y) {
    std::string row;
    for (long x = 0; x < image.width; ++x) {
      size_t i = static_cast<size_t>((y * image.width + x) * 3);
      row += static_cast<char>(image.rgb[i + 2]);
      row += static_cast<char>(image.rgb[i + 1]);
      row += static_cast<char>(image.rgb[i]);
    }
    row.resize(row_bytes, '\0');
    out += row;
  }
  return out;
}

// Writes to a temporary file first so that a failure never leaves a
// half-written image under the requested name.
void writeFileAtomically(const std::string& file, const std::string& data) {
  std::string temporary = file + ".part";
  {
    std::ofstream out(temporary.c_str(), std::ios::binary);
    out.write(data.data(), static_cast<std::streamsize>(data.size()));
    out.close();
    if (!out) {
      std::remove(temporary.c_str());
      throw InputError(file + ": cannot write file");
    }
  }
  if (std::rename(temporary.c_str(), file.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw InputError(file + ": cannot write file");
  }
}

void writePpm(std::ostream& out, const Image& image) {
  out << "P6\n" << image.width << " " << image.height << "\n255\n";
  out.write(reinterpret_cast<const char*>(&image.rgb[0]),
            static_cast<std::streamsize>(image.rgb.size()));
  out.flush();
}

int run(int argc, char** argv) {
  Options options;
  if (!parseArguments(argc, argv, options)) {
    printUsage(std::cout);
    return 0;
  }
  Scene scene = readObj(options.file, options.reverse);
  std::cerr << "read " << scene.triangles.size() << " triangles, "
            << scene.vertices << " vertices and " << scene.normals
            << " normals from " << options.file << "\n";
  std::chrono::steady_clock::time_point start =
      std::chrono::steady_clock::now();
  Image image = render(scene, options.width, options.height);
  double seconds = std::chrono::duration<double>(
                       std::chrono::steady_clock::now() - start).count();
  writeFileAtomically(options.bmp_file, encodeBmp(image));
  if (options.ppm) writePpm(std::cout, image);
  stats.print(std::cerr, seconds);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::bad_alloc&) {
    std::cerr << "raytracer: out of memory\n";
  } catch (const std::exception& error) {
    std::cerr << "raytracer: " << error.what() << "\n";
  }
  return 1;
}
