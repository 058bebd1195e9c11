#include "render/scene_renderer.h"

#include <GLES3/gl3.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <unordered_map>

namespace motive {

cv::Scalar ObjectColor(int obj_id) {
  // Tableau 10, BGR: distinct on a video frame and in print.
  static const std::array<cv::Scalar, 10> kPalette = {
      cv::Scalar(180, 119, 31),  cv::Scalar(14, 127, 255),  cv::Scalar(44, 160, 44),
      cv::Scalar(40, 39, 214),   cv::Scalar(189, 103, 148), cv::Scalar(75, 86, 140),
      cv::Scalar(194, 119, 227), cv::Scalar(127, 127, 127), cv::Scalar(34, 189, 188),
      cv::Scalar(207, 190, 23)};
  const int n = static_cast<int>(kPalette.size());
  return kPalette[static_cast<std::size_t>(((obj_id % n) + n) % n)];
}

cv::Scalar RegionColor(const std::string& region_name) {
  if (region_name.find("stove") != std::string::npos) return cv::Scalar(70, 80, 200);
  if (region_name.find("storage") != std::string::npos) return cv::Scalar(190, 140, 90);
  if (region_name.find("workspace") != std::string::npos) return cv::Scalar(110, 180, 110);
  return cv::Scalar(150, 150, 150);
}

std::optional<Eigen::Vector2d> ProjectToPixel(const CameraFrame& camera, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d p_C = camera.X_CW * p_W;
  if (!(p_C.z() > 0.0)) return std::nullopt;
  const Eigen::Vector3d uvw = camera.K * p_C;
  return Eigen::Vector2d(uvw.x() / uvw.z(), uvw.y() / uvw.z());
}

namespace {

// The image is rendered with window row 0 = image row 0, so glReadPixels
// returns it top row first and no flip is needed. Hence OpenCV pixel (u, v),
// whose centre is window (u + 0.5, v + 0.5), is at
//   ndc = (2 (u + 0.5) / W - 1, 2 (v + 0.5) / H - 1).
Eigen::Matrix4d ProjectionFromIntrinsics(const Eigen::Matrix3d& K, int width, int height,
                                         double near_m, double far_m) {
  const double W = width, H = height;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = 2.0 * K(0, 0) / W;
  P(0, 1) = 2.0 * K(0, 1) / W;
  P(0, 2) = 2.0 * (K(0, 2) + 0.5) / W - 1.0;
  P(1, 1) = 2.0 * K(1, 1) / H;
  P(1, 2) = 2.0 * (K(1, 2) + 0.5) / H - 1.0;
  P(2, 2) = (far_m + near_m) / (far_m - near_m);
  P(2, 3) = -2.0 * far_m * near_m / (far_m - near_m);
  P(3, 2) = 1.0;
  return P;
}

Eigen::Vector4f Rgba(const cv::Scalar& bgr, double alpha) {
  return Eigen::Vector4f(static_cast<float>(bgr[2] / 255.0), static_cast<float>(bgr[1] / 255.0),
                         static_cast<float>(bgr[0] / 255.0),
                         static_cast<float>(std::clamp(alpha, 0.0, 1.0)));
}

const char* GlErrorName(GLenum code) {
  switch (code) {
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    default: return "unknown GL error";
  }
}

void ThrowOnGlError(const char* where) {
  const GLenum code = glGetError();
  if (code == GL_NO_ERROR) return;
  while (glGetError() != GL_NO_ERROR) {
  }
  throw RenderError(std::string("OpenGL error ") + GlErrorName(code) + " in " + where);
}

constexpr const char* kLitVertexShader = R"(#version 300 es
uniform mat4 u_mvp;
uniform mat4 u_model_view;
in vec3 a_position;
out vec3 v_position_C;
void main() {
  v_position_C = (u_model_view * vec4(a_position, 1.0)).xyz;
  gl_Position = u_mvp * vec4(a_position, 1.0);
}
)";

// Flat shading from screen-space derivatives: meshes need no normals, and a
// face is lit from whichever side the camera sees (meshes from the wild are
// not consistently oriented).
constexpr const char* kLitFragmentShader = R"(#version 300 es
precision highp float;
uniform vec4 u_color;
uniform vec3 u_light_C;
in vec3 v_position_C;
out vec4 o_color;
void main() {
  vec3 normal = normalize(cross(dFdx(v_position_C), dFdy(v_position_C)));
  vec3 to_camera = normalize(-v_position_C);
  if (dot(normal, to_camera) < 0.0) normal = -normal;
  float shade = 0.35 + 0.45 * max(dot(normal, u_light_C), 0.0) + 0.25 * max(dot(normal, to_camera), 0.0);
  o_color = vec4(min(u_color.rgb * shade, vec3(1.0)), u_color.a);
}
)";

constexpr const char* kFlatVertexShader = R"(#version 300 es
in vec3 a_ndc;
in vec4 a_color;
out vec4 v_color;
void main() {
  v_color = a_color;
  gl_Position = vec4(a_ndc, 1.0);
}
)";

constexpr const char* kFlatFragmentShader = R"(#version 300 es
precision mediump float;
in vec4 v_color;
out vec4 o_color;
void main() { o_color = v_color; }
)";

// One triangle covering the viewport; uv (0, 0) is window row 0, which is
// image row 0, which is the first row uploaded.
constexpr const char* kBackgroundVertexShader = R"(#version 300 es
out vec2 v_uv;
void main() {
  vec2 corner = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
  v_uv = (corner + 1.0) * 0.5;
  gl_Position = vec4(corner, 0.0, 1.0);
}
)";

// The texture holds BGR bytes uploaded as RGB.
constexpr const char* kBackgroundFragmentShader = R"(#version 300 es
precision mediump float;
uniform sampler2D u_image;
in vec2 v_uv;
out vec4 o_color;
void main() { o_color = vec4(texture(u_image, v_uv).bgr, 1.0); }
)";

// Throws RenderError("<failure>: <info log>") when `object` (a shader or a
// program) did not build by its `status` (GL_COMPILE_STATUS, GL_LINK_STATUS),
// deleting it first; get_iv, get_log, remove: glGetShaderiv,
// glGetShaderInfoLog, glDeleteShader or their program counterparts.
template <typename GetIv, typename GetLog, typename Remove>
void ThrowUnlessBuilt(GLuint object, GLenum status, GetIv get_iv, GetLog get_log, Remove remove,
                      const std::string& failure) {
  GLint ok = GL_FALSE;
  get_iv(object, status, &ok);
  if (ok == GL_TRUE) return;
  char log[2048] = {0};
  get_log(object, sizeof log, nullptr, log);
  remove(object);
  throw RenderError(failure + ": " + log);
}

GLuint CompileShader(GLenum type, const char* source, const char* name) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  ThrowUnlessBuilt(shader, GL_COMPILE_STATUS, glGetShaderiv, glGetShaderInfoLog, glDeleteShader,
                   std::string("cannot compile the ") + name + " shader");
  return shader;
}

GLuint LinkProgram(const char* vertex_source, const char* fragment_source, const char* name) {
  const GLuint vertex = CompileShader(GL_VERTEX_SHADER, vertex_source, name);
  const GLuint fragment = CompileShader(GL_FRAGMENT_SHADER, fragment_source, name);
  const GLuint program = glCreateProgram();
  glAttachShader(program, vertex);
  glAttachShader(program, fragment);
  glLinkProgram(program);
  glDeleteShader(vertex);
  glDeleteShader(fragment);
  ThrowUnlessBuilt(program, GL_LINK_STATUS, glGetProgramiv, glGetProgramInfoLog, glDeleteProgram,
                   std::string("cannot link the ") + name + " shader program");
  return program;
}

// The polygon filled at height z, by ear clipping (either orientation);
// degenerate input yields the triangles found before it degenerated.
TriangleMesh PolygonMesh(const Polygon2& polygon_with_repeats, double z) {
  // A repeated point (often the first one, closing the ring) makes a
  // zero-area ear that would stop the clipping.
  Polygon2 polygon;
  for (const auto& point : polygon_with_repeats)
    if (polygon.empty() || (point - polygon.back()).norm() > 1e-12) polygon.push_back(point);
  while (polygon.size() > 1 && (polygon.front() - polygon.back()).norm() <= 1e-12) polygon.pop_back();
  TriangleMesh mesh;
  for (const auto& point : polygon) mesh.vertices.emplace_back(point.x(), point.y(), z);
  auto& triangles = mesh.triangles;
  const int n = static_cast<int>(polygon.size());
  if (n < 3) return mesh;
  double twice_area = 0.0;
  for (int i = 0; i < n; ++i) {
    const auto& a = polygon[static_cast<std::size_t>(i)];
    const auto& b = polygon[static_cast<std::size_t>((i + 1) % n)];
    twice_area += a.x() * b.y() - b.x() * a.y();
  }
  std::vector<int> remaining(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) remaining[static_cast<std::size_t>(i)] = twice_area >= 0 ? i : n - 1 - i;
  const auto cross = [&](int a, int b, int c) {
    const Eigen::Vector2d ab = polygon[static_cast<std::size_t>(b)] - polygon[static_cast<std::size_t>(a)];
    const Eigen::Vector2d ac = polygon[static_cast<std::size_t>(c)] - polygon[static_cast<std::size_t>(a)];
    return ab.x() * ac.y() - ab.y() * ac.x();
  };
  while (remaining.size() > 3) {
    const int m = static_cast<int>(remaining.size());
    bool clipped = false;
    for (int i = 0; i < m && !clipped; ++i) {
      const int a = remaining[static_cast<std::size_t>((i + m - 1) % m)];
      const int b = remaining[static_cast<std::size_t>(i)];
      const int c = remaining[static_cast<std::size_t>((i + 1) % m)];
      if (cross(a, b, c) <= 1e-15) continue;
      bool contains_other = false;
      for (int j : remaining) {
        if (j == a || j == b || j == c) continue;
        if (cross(a, b, j) >= 0 && cross(b, c, j) >= 0 && cross(c, a, j) >= 0) {
          contains_other = true;
          break;
        }
      }
      if (contains_other) continue;
      triangles.emplace_back(a, b, c);
      remaining.erase(remaining.begin() + i);
      clipped = true;
    }
    if (!clipped) return mesh;
  }
  triangles.emplace_back(remaining[0], remaining[1], remaining[2]);
  return mesh;
}

uint64_t MeshFingerprint(const TriangleMesh& mesh) {
  // FNV-1a over 64-bit words: cheap enough to run per object per frame.
  uint64_t hash = 1469598103934665603ull;
  const auto mix = [&hash](uint64_t word) {
    hash ^= word;
    hash *= 1099511628211ull;
  };
  mix(mesh.vertices.size());
  mix(mesh.triangles.size());
  for (const auto& v : mesh.vertices)
    for (int k = 0; k < 3; ++k) {
      uint64_t word;
      const double value = v[k];
      std::memcpy(&word, &value, sizeof word);
      mix(word);
    }
  for (const auto& t : mesh.triangles)
    mix((static_cast<uint64_t>(static_cast<uint32_t>(t[0])) << 32) ^
        (static_cast<uint64_t>(static_cast<uint32_t>(t[1])) << 16) ^
        static_cast<uint64_t>(static_cast<uint32_t>(t[2])));
  return hash;
}

// A vertex of the screen-space layers (lines, markers).
struct FlatVertex {
  float x, y, z;
  float r, g, b, a;
};

}  // namespace

struct Renderer::Gl {
  struct GpuMesh {
    GLuint vertex_array = 0, vertex_buffer = 0, index_buffer = 0;
    GLsizei index_count = 0;
    uint64_t fingerprint = 0;
  };

  GLuint lit_program = 0, flat_program = 0, background_program = 0;
  GLint lit_mvp = -1, lit_model_view = -1, lit_color = -1, lit_light = -1, lit_position = -1;
  GLint flat_ndc = -1, flat_color = -1, background_image = -1;

  GLuint draw_framebuffer = 0, resolve_framebuffer = 0;
  GLuint color_renderbuffer = 0, depth_renderbuffer = 0, resolve_renderbuffer = 0;
  int samples = 1;

  GpuMesh stream_mesh;  // table, regions, hulls: re-filled per draw
  GLuint flat_vertex_array = 0, flat_vertex_buffer = 0;
  GLuint empty_vertex_array = 0;
  GLuint background_texture = 0;
  int background_width = 0, background_height = 0;

  std::unordered_map<int, GpuMesh> meshes;  // by obj_id
  cv::Mat rgba;                             // read-back buffer
  cv::Mat background_scratch;

  void DeleteMesh(GpuMesh& mesh) {
    glDeleteVertexArrays(1, &mesh.vertex_array);
    glDeleteBuffers(1, &mesh.vertex_buffer);
    glDeleteBuffers(1, &mesh.index_buffer);
    mesh = GpuMesh{};
  }

  void CreateMeshBuffers(GpuMesh& mesh) {
    glGenVertexArrays(1, &mesh.vertex_array);
    glGenBuffers(1, &mesh.vertex_buffer);
    glGenBuffers(1, &mesh.index_buffer);
    glBindVertexArray(mesh.vertex_array);
    glBindBuffer(GL_ARRAY_BUFFER, mesh.vertex_buffer);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, mesh.index_buffer);
    glEnableVertexAttribArray(static_cast<GLuint>(lit_position));
    glVertexAttribPointer(static_cast<GLuint>(lit_position), 3, GL_FLOAT, GL_FALSE,
                          3 * sizeof(float), nullptr);
    glBindVertexArray(0);
  }

  void UploadMesh(GpuMesh& mesh, const std::vector<float>& positions,
                  const std::vector<GLuint>& indices, GLenum usage) {
    glBindVertexArray(mesh.vertex_array);
    glBindBuffer(GL_ARRAY_BUFFER, mesh.vertex_buffer);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(positions.size() * sizeof(float)),
                 positions.data(), usage);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(GLuint)),
                 indices.data(), usage);
    mesh.index_count = static_cast<GLsizei>(indices.size());
    glBindVertexArray(0);
  }

  static void Flatten(const TriangleMesh& mesh, std::vector<float>& positions,
                      std::vector<GLuint>& indices) {
    positions.clear();
    indices.clear();
    positions.reserve(mesh.vertices.size() * 3);
    for (const auto& v : mesh.vertices)
      for (int k = 0; k < 3; ++k) positions.push_back(static_cast<float>(v[k]));
    const int n = static_cast<int>(mesh.vertices.size());
    indices.reserve(mesh.triangles.size() * 3);
    for (const auto& t : mesh.triangles) {
      if (t.minCoeff() < 0 || t.maxCoeff() >= n)
        throw RenderError("cannot draw a mesh whose triangle (" + std::to_string(t[0]) + ", " +
                          std::to_string(t[1]) + ", " + std::to_string(t[2]) + ") refers to a vertex outside 0.." +
                          std::to_string(n - 1));
      for (int k = 0; k < 3; ++k) indices.push_back(static_cast<GLuint>(t[k]));
    }
  }

  const GpuMesh& ObjectMesh(const ObjectModel& object) {
    const uint64_t fingerprint = MeshFingerprint(object.mesh);
    auto found = meshes.find(object.obj_id);
    if (found != meshes.end() && found->second.fingerprint == fingerprint) return found->second;
    GpuMesh& mesh = meshes[object.obj_id];
    if (mesh.vertex_array == 0) CreateMeshBuffers(mesh);
    std::vector<float> positions;
    std::vector<GLuint> indices;
    Flatten(object.mesh, positions, indices);
    UploadMesh(mesh, positions, indices, GL_STATIC_DRAW);
    mesh.fingerprint = fingerprint;
    return mesh;
  }

  void DrawLit(const GpuMesh& mesh, const Eigen::Matrix4d& projection,
               const Eigen::Isometry3d& X_CM, const Eigen::Vector4f& rgba_color) {
    if (mesh.index_count == 0) return;
    const Eigen::Matrix4f model_view = X_CM.matrix().cast<float>();
    const Eigen::Matrix4f mvp = (projection * X_CM.matrix()).cast<float>();
    glUniformMatrix4fv(lit_mvp, 1, GL_FALSE, mvp.data());
    glUniformMatrix4fv(lit_model_view, 1, GL_FALSE, model_view.data());
    glUniform4fv(lit_color, 1, rgba_color.data());
    glBindVertexArray(mesh.vertex_array);
    glDrawElements(GL_TRIANGLES, mesh.index_count, GL_UNSIGNED_INT, nullptr);
  }

  void DrawStreamed(const TriangleMesh& mesh_W, const Eigen::Matrix4d& projection,
                    const Eigen::Isometry3d& X_CW, const Eigen::Vector4f& rgba_color) {
    std::vector<float> positions;
    std::vector<GLuint> indices;
    Flatten(mesh_W, positions, indices);
    if (indices.empty()) return;
    UploadMesh(stream_mesh, positions, indices, GL_STREAM_DRAW);
    DrawLit(stream_mesh, projection, X_CW, rgba_color);
  }

  void DrawFlat(const std::vector<FlatVertex>& vertices) {
    if (vertices.empty()) return;
    glUseProgram(flat_program);
    glBindVertexArray(flat_vertex_array);
    glBindBuffer(GL_ARRAY_BUFFER, flat_vertex_buffer);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(FlatVertex)),
                 vertices.data(), GL_STREAM_DRAW);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(vertices.size()));
    glBindVertexArray(0);
  }

  void DrawBackground(const cv::Mat& image, int width, int height) {
    if (image.empty() || image.depth() != CV_8U ||
        (image.channels() != 3 && image.channels() != 1 && image.channels() != 4))
      throw RenderError("the background image must be a non-empty 8-bit BGR (or gray, or BGRA) image");
    const cv::Mat* bgr = &image;
    if (image.channels() == 1) {
      cv::cvtColor(image, background_scratch, cv::COLOR_GRAY2BGR);
      bgr = &background_scratch;
    } else if (image.channels() == 4) {
      cv::cvtColor(image, background_scratch, cv::COLOR_BGRA2BGR);
      bgr = &background_scratch;
    } else if (!image.isContinuous()) {
      background_scratch = image.clone();
      bgr = &background_scratch;
    }
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, background_texture);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    if (bgr->cols != background_width || bgr->rows != background_height) {
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, bgr->cols, bgr->rows, 0, GL_RGB, GL_UNSIGNED_BYTE,
                   bgr->data);
      background_width = bgr->cols;
      background_height = bgr->rows;
    } else {
      glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, bgr->cols, bgr->rows, GL_RGB, GL_UNSIGNED_BYTE,
                      bgr->data);
    }
    // Same size: a texel per pixel, copied exactly.
    const GLint filter = (bgr->cols == width && bgr->rows == height) ? GL_NEAREST : GL_LINEAR;
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glUseProgram(background_program);
    glUniform1i(background_image, 0);
    glBindVertexArray(empty_vertex_array);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
  }
};

namespace {

// Screen-space geometry for the line and marker layers, in OpenCV pixel
// coordinates plus the NDC depth of the point they belong to.
class FlatGeometry {
 public:
  FlatGeometry(const CameraFrame& camera, const Eigen::Matrix4d& projection, int width, int height,
               double near_m)
      : camera_(camera), projection_(projection), width_(width), height_(height), near_m_(near_m) {}

  // A band of `width_px` along the polyline, mitred at joints, clipped at
  // the near plane (a polyline passing behind the camera splits in pieces).
  void AddPolyline(const Polyline3& line, std::vector<FlatVertex>& out) const {
    if (line.points_W.size() < 2 || !(line.width_px > 0.0)) return;
    const Eigen::Vector4f color = Rgba(line.color, line.alpha);
    const double clip_z = near_m_ * 1.0001;
    std::vector<Eigen::Vector3d> piece;  // camera frame, in front of the near plane
    Eigen::Vector3d previous_C = camera_.X_CW * line.points_W[0];
    if (previous_C.z() >= clip_z) piece.push_back(previous_C);
    for (std::size_t i = 1; i < line.points_W.size(); ++i) {
      const Eigen::Vector3d p_C = camera_.X_CW * line.points_W[i];
      const bool previous_in = previous_C.z() >= clip_z, current_in = p_C.z() >= clip_z;
      if (previous_in != current_in) {
        const double t = (clip_z - previous_C.z()) / (p_C.z() - previous_C.z());
        Eigen::Vector3d crossing = previous_C + t * (p_C - previous_C);
        crossing.z() = clip_z;
        piece.push_back(crossing);
        if (!current_in) {
          AddBand(piece, line.width_px, color, out);
          piece.clear();
        }
      }
      if (current_in) piece.push_back(p_C);
      previous_C = p_C;
    }
    AddBand(piece, line.width_px, color, out);
  }

  void AddMarker(const Marker3& marker, std::vector<FlatVertex>& out) const {
    const Eigen::Vector3d p_C = camera_.X_CW * marker.p_W;
    if (p_C.z() < near_m_ || !(marker.radius_px > 0.0)) return;
    const Eigen::Vector4f color = Rgba(marker.color, marker.alpha);
    const Eigen::Vector2d centre = Pixel(p_C);
    const float depth = Depth(p_C);
    constexpr int kSides = 20;
    for (int k = 0; k < kSides; ++k) {
      const double a0 = 2.0 * M_PI * k / kSides, a1 = 2.0 * M_PI * (k + 1) / kSides;
      Push(out, centre, depth, color);
      Push(out, centre + marker.radius_px * Eigen::Vector2d(std::cos(a0), std::sin(a0)), depth, color);
      Push(out, centre + marker.radius_px * Eigen::Vector2d(std::cos(a1), std::sin(a1)), depth, color);
    }
  }

 private:
  Eigen::Vector2d Pixel(const Eigen::Vector3d& p_C) const {
    const Eigen::Vector3d uvw = camera_.K * p_C;
    return uvw.head<2>() / uvw.z();
  }

  // NDC depth pulled slightly towards the camera so that a line lying on a
  // surface is not hidden by it.
  float Depth(const Eigen::Vector3d& p_C) const {
    const double z = p_C.z() * 0.998;
    const double ndc_z = (projection_(2, 2) * z + projection_(2, 3)) / z;
    // Beyond the far plane or at the near one: keep it drawn, at the limit.
    return static_cast<float>(std::clamp(ndc_z, -1.0, 1.0));
  }

  void Push(std::vector<FlatVertex>& out, const Eigen::Vector2d& pixel, float depth,
            const Eigen::Vector4f& color) const {
    out.push_back({static_cast<float>(2.0 * (pixel.x() + 0.5) / width_ - 1.0),
                   static_cast<float>(2.0 * (pixel.y() + 0.5) / height_ - 1.0), depth, color[0],
                   color[1], color[2], color[3]});
  }

  void AddBand(const std::vector<Eigen::Vector3d>& points_C, double width_px,
               const Eigen::Vector4f& color, std::vector<FlatVertex>& out) const {
    std::vector<Eigen::Vector2d> pixels;
    std::vector<float> depths;
    for (const auto& p_C : points_C) {
      const Eigen::Vector2d pixel = Pixel(p_C);
      if (!pixels.empty() && (pixel - pixels.back()).norm() < 1e-3) continue;
      pixels.push_back(pixel);
      depths.push_back(Depth(p_C));
    }
    const std::size_t n = pixels.size();
    if (n < 2) return;
    const double half_width = 0.5 * width_px;
    std::vector<Eigen::Vector2d> left(n), right(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector2d d_in =
          i == 0 ? (pixels[1] - pixels[0]).normalized() : (pixels[i] - pixels[i - 1]).normalized();
      const Eigen::Vector2d d_out =
          i + 1 < n ? (pixels[i + 1] - pixels[i]).normalized() : d_in;
      const Eigen::Vector2d n_in(-d_in.y(), d_in.x()), n_out(-d_out.y(), d_out.x());
      Eigen::Vector2d miter = n_in + n_out;
      double length = half_width;
      if (miter.norm() < 1e-6) {
        miter = n_in;  // the line turns back on itself
      } else {
        miter.normalize();
        // Cap the mitre of sharp turns at twice the width.
        length = half_width / std::max(miter.dot(n_in), 0.25);
      }
      left[i] = pixels[i] + length * miter;
      right[i] = pixels[i] - length * miter;
    }
    for (std::size_t i = 0; i + 1 < n; ++i) {
      Push(out, left[i], depths[i], color);
      Push(out, right[i], depths[i], color);
      Push(out, left[i + 1], depths[i + 1], color);
      Push(out, left[i + 1], depths[i + 1], color);
      Push(out, right[i], depths[i], color);
      Push(out, right[i + 1], depths[i + 1], color);
    }
  }

  const CameraFrame& camera_;
  const Eigen::Matrix4d& projection_;
  double width_, height_, near_m_;
};

}  // namespace

Renderer::Renderer(const RendererOptions& options) : options_(options) {
  if (options.width <= 0 || options.height <= 0)
    throw RenderError("Renderer: image size must be positive, got " + std::to_string(options.width) +
                      "x" + std::to_string(options.height));
  if (!(options.near_m > 0.0) || !(options.far_m > options.near_m))
    throw RenderError("Renderer: need 0 < near_m < far_m");
  context_ = std::make_unique<EglContext>();
  gl_ = std::make_unique<Gl>();
  Gl& gl = *gl_;

  gl.lit_program = LinkProgram(kLitVertexShader, kLitFragmentShader, "lit mesh");
  gl.lit_mvp = glGetUniformLocation(gl.lit_program, "u_mvp");
  gl.lit_model_view = glGetUniformLocation(gl.lit_program, "u_model_view");
  gl.lit_color = glGetUniformLocation(gl.lit_program, "u_color");
  gl.lit_light = glGetUniformLocation(gl.lit_program, "u_light_C");
  gl.lit_position = glGetAttribLocation(gl.lit_program, "a_position");
  gl.flat_program = LinkProgram(kFlatVertexShader, kFlatFragmentShader, "screen-space");
  gl.flat_ndc = glGetAttribLocation(gl.flat_program, "a_ndc");
  gl.flat_color = glGetAttribLocation(gl.flat_program, "a_color");
  gl.background_program = LinkProgram(kBackgroundVertexShader, kBackgroundFragmentShader, "background");
  gl.background_image = glGetUniformLocation(gl.background_program, "u_image");

  GLint max_samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  gl.samples = std::max(1, std::min(options.msaa_samples, static_cast<int>(max_samples)));

  glGenRenderbuffers(1, &gl.color_renderbuffer);
  glBindRenderbuffer(GL_RENDERBUFFER, gl.color_renderbuffer);
  if (gl.samples > 1)
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, gl.samples, GL_RGBA8, options.width, options.height);
  else
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, options.width, options.height);
  glGenRenderbuffers(1, &gl.depth_renderbuffer);
  glBindRenderbuffer(GL_RENDERBUFFER, gl.depth_renderbuffer);
  if (gl.samples > 1)
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, gl.samples, GL_DEPTH_COMPONENT24,
                                     options.width, options.height);
  else
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, options.width, options.height);
  glGenFramebuffers(1, &gl.draw_framebuffer);
  glBindFramebuffer(GL_FRAMEBUFFER, gl.draw_framebuffer);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, gl.color_renderbuffer);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, gl.depth_renderbuffer);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw RenderError("the " + std::to_string(gl.samples) + "-sample framebuffer of " +
                      std::to_string(options.width) + "x" + std::to_string(options.height) +
                      " is incomplete");
  if (gl.samples > 1) {
    glGenRenderbuffers(1, &gl.resolve_renderbuffer);
    glBindRenderbuffer(GL_RENDERBUFFER, gl.resolve_renderbuffer);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, options.width, options.height);
    glGenFramebuffers(1, &gl.resolve_framebuffer);
    glBindFramebuffer(GL_FRAMEBUFFER, gl.resolve_framebuffer);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                              gl.resolve_renderbuffer);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw RenderError("the resolve framebuffer is incomplete");
  }

  gl.CreateMeshBuffers(gl.stream_mesh);
  glGenVertexArrays(1, &gl.flat_vertex_array);
  glGenBuffers(1, &gl.flat_vertex_buffer);
  glBindVertexArray(gl.flat_vertex_array);
  glBindBuffer(GL_ARRAY_BUFFER, gl.flat_vertex_buffer);
  glEnableVertexAttribArray(static_cast<GLuint>(gl.flat_ndc));
  glVertexAttribPointer(static_cast<GLuint>(gl.flat_ndc), 3, GL_FLOAT, GL_FALSE, sizeof(FlatVertex),
                        nullptr);
  glEnableVertexAttribArray(static_cast<GLuint>(gl.flat_color));
  glVertexAttribPointer(static_cast<GLuint>(gl.flat_color), 4, GL_FLOAT, GL_FALSE, sizeof(FlatVertex),
                        reinterpret_cast<const void*>(3 * sizeof(float)));
  glBindVertexArray(0);
  glGenVertexArrays(1, &gl.empty_vertex_array);
  glGenTextures(1, &gl.background_texture);
  ThrowOnGlError("Renderer setup");
}

Renderer::~Renderer() {
  if (!gl_ || !context_) return;
  try {
    context_->MakeCurrent();
  } catch (const RenderError&) {
    return;  // the context goes with its objects
  }
  Gl& gl = *gl_;
  for (auto& entry : gl.meshes) gl.DeleteMesh(entry.second);
  gl.DeleteMesh(gl.stream_mesh);
  glDeleteVertexArrays(1, &gl.flat_vertex_array);
  glDeleteVertexArrays(1, &gl.empty_vertex_array);
  glDeleteBuffers(1, &gl.flat_vertex_buffer);
  glDeleteTextures(1, &gl.background_texture);
  glDeleteFramebuffers(1, &gl.draw_framebuffer);
  glDeleteFramebuffers(1, &gl.resolve_framebuffer);
  glDeleteRenderbuffers(1, &gl.color_renderbuffer);
  glDeleteRenderbuffers(1, &gl.depth_renderbuffer);
  glDeleteRenderbuffers(1, &gl.resolve_renderbuffer);
  glDeleteProgram(gl.lit_program);
  glDeleteProgram(gl.flat_program);
  glDeleteProgram(gl.background_program);
}

void Renderer::ReleaseContext() { context_->Release(); }

void Renderer::WarmUp() {
  CameraFrame camera;
  camera.K << options_.width, 0, options_.width / 2.0, 0, options_.width, options_.height / 2.0, 0, 0, 1;
  RenderScene scene;
  TranslucentMesh mesh;  // a tetrahedron a metre in front of the camera
  mesh.mesh_W.vertices = {{-0.1, -0.1, 1.0}, {0.1, -0.1, 1.0}, {0.0, 0.1, 1.0}, {0.0, 0.0, 1.2}};
  mesh.mesh_W.triangles = {{0, 1, 2}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
  scene.hulls.push_back(mesh);
  cv::Mat picture;
  RenderPremultiplied(camera, scene, picture);
}

int Renderer::msaa_samples() const { return gl_->samples; }

std::string Renderer::description() const {
  return "EGL " + context_->platform() + ", " + context_->description() + ", " +
         std::to_string(gl_->samples) + " sample(s) per pixel";
}

cv::Mat Renderer::Render(const CameraFrame& camera, const RenderScene& scene) {
  cv::Mat image;
  Render(camera, scene, image);
  return image;
}

void Renderer::Render(const CameraFrame& camera, const RenderScene& scene, cv::Mat& image_bgr) {
  Draw(camera, scene, false);
  cv::cvtColor(gl_->rgba, image_bgr, cv::COLOR_RGBA2BGR);
}

void Renderer::RenderPremultiplied(const CameraFrame& camera, const RenderScene& scene, cv::Mat& image_bgra) {
  Draw(camera, scene, true);
  cv::cvtColor(gl_->rgba, image_bgra, cv::COLOR_RGBA2BGRA);
}

// Draws the scene and reads it back into gl_->rgba.
void Renderer::Draw(const CameraFrame& camera, const RenderScene& scene, bool transparent) {
  if (!scene.objects.empty() && scene.domain == nullptr)
    throw RenderError("RenderScene has objects but no domain to take their meshes from");
  context_->MakeCurrent();
  Gl& gl = *gl_;
  const int width = options_.width, height = options_.height;
  const Eigen::Matrix4d projection =
      ProjectionFromIntrinsics(camera.K, width, height, options_.near_m, options_.far_m);
  const Eigen::Isometry3d& X_CW = camera.X_CW;

  glBindFramebuffer(GL_FRAMEBUFFER, gl.draw_framebuffer);
  glViewport(0, 0, width, height);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
  if (transparent)
    glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  else
    glClearColor(static_cast<float>(scene.clear_color[2] / 255.0),
                 static_cast<float>(scene.clear_color[1] / 255.0),
                 static_cast<float>(scene.clear_color[0] / 255.0), 1.0f);
  glClearDepthf(1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

  if (scene.background != nullptr) {
    glDisable(GL_DEPTH_TEST);
    gl.DrawBackground(*scene.background, width, height);
  }

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glUseProgram(gl.lit_program);
  const Eigen::Vector3f light_C =
      (X_CW.linear() * Eigen::Vector3d(0.35, -0.25, 1.0).normalized()).cast<float>();
  glUniform3fv(gl.lit_light, 1, light_C.data());

  if (scene.domain != nullptr && scene.draw_table) {
    const Eigen::Vector2d& lo = scene.domain->table_min;
    const Eigen::Vector2d& hi = scene.domain->table_max;
    TriangleMesh table;
    table.vertices = {{lo.x(), lo.y(), 0.0}, {hi.x(), lo.y(), 0.0}, {hi.x(), hi.y(), 0.0}, {lo.x(), hi.y(), 0.0}};
    table.triangles = {{0, 1, 2}, {0, 2, 3}};
    gl.DrawStreamed(table, projection, X_CW, Rgba(cv::Scalar(165, 190, 210), 1.0));
  }
  if (scene.domain != nullptr && scene.draw_regions) {
    // A millimetre above the table: clear of it in a 24-bit depth buffer
    // at any distance the camera sees the table from.
    constexpr double kRegionHeight = 0.001;
    for (const Region& region : scene.domain->regions) {
      gl.DrawStreamed(PolygonMesh(region.polygon, kRegionHeight), projection, X_CW,
                      Rgba(RegionColor(region.name), 1.0));
    }
  }

  const auto object_model = [&](int obj_id) -> const ObjectModel& {
    const ObjectModel* model = scene.domain->FindObjectById(obj_id);
    if (model == nullptr)
      throw RenderError("cannot draw object " + std::to_string(obj_id) + ": it is not in domain '" +
                        scene.domain->name + "'");
    return *model;
  };
  for (const ObjectDraw& object : scene.objects) {
    if (object.alpha < 1.0) continue;
    const ObjectModel& model = object_model(object.obj_id);
    gl.DrawLit(gl.ObjectMesh(model), projection, X_CW * object.X_WO,
               Rgba(object.color.value_or(ObjectColor(object.obj_id)), 1.0));
  }

  // Translucent layers see the opaque depth but leave it alone, so they
  // never hide each other or what lies behind them.
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  for (const ObjectDraw& object : scene.objects) {
    if (!(object.alpha < 1.0) || object.alpha <= 0.0) continue;
    const ObjectModel& model = object_model(object.obj_id);
    gl.DrawLit(gl.ObjectMesh(model), projection, X_CW * object.X_WO,
               Rgba(object.color.value_or(ObjectColor(object.obj_id)), object.alpha));
  }
  for (const TranslucentMesh& hull : scene.hulls)
    gl.DrawStreamed(hull.mesh_W, projection, X_CW, Rgba(hull.color, hull.alpha));

  const FlatGeometry geometry(camera, projection, width, height, options_.near_m);
  std::vector<FlatVertex> tested, untested;
  for (const Polyline3& line : scene.lines) geometry.AddPolyline(line, line.depth_test ? tested : untested);
  for (const Marker3& marker : scene.markers)
    geometry.AddMarker(marker, marker.depth_test ? tested : untested);
  glDepthFunc(GL_LEQUAL);
  gl.DrawFlat(tested);
  glDisable(GL_DEPTH_TEST);
  gl.DrawFlat(untested);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);

  GLuint read_framebuffer = gl.draw_framebuffer;
  if (gl.samples > 1) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, gl.draw_framebuffer);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, gl.resolve_framebuffer);
    glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    read_framebuffer = gl.resolve_framebuffer;
  }
  glBindFramebuffer(GL_FRAMEBUFFER, read_framebuffer);
  gl.rgba.create(height, width, CV_8UC4);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, gl.rgba.data);
  ThrowOnGlError("Renderer::Render");
}

}  // namespace motive
