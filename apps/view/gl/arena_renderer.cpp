#include "view/gl/arena_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace stigmergy::view {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
// Below these sizes on screen a puck or a robot is drawn bigger, so that a swarm seen whole stays visible.
constexpr double kMinPuckPx = 0.75;  // at least the pixel the centre is in
constexpr double kMinRobotPx = 2.0;
// Pucks up to this radius on screen are drawn by the processor into one image (their halos too): a software
// rasteriser spends microseconds on every primitive, and 100,000 pucks seen whole are a few pixels each.
constexpr double kSplatMaxPx = 4.0;
constexpr double kSplatRobotPx = 6.0;  // and robots up to this radius

// The viewer's own colours; the rest are the scene style's (stigmergy/scene_style.hpp), the snapshots' too.
constexpr Rgb kSelectionColour{255, 140, 0};
constexpr Rgb kGoalColour{44, 160, 44};
constexpr Rgb kTrailColour = kRobotOutline;

struct Rgba8 {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
};
Rgba8 rgba(Rgb c, double alpha = 1.0) { return {c.r, c.g, c.b, static_cast<std::uint8_t>(std::lround(alpha * 255))}; }

struct DiscInstance {
  float x, y;
  Rgba8 fill, outline;
  float lift_px;
};
struct RobotInstance {
  float x, y, c, s, flags;
};
struct SolidVertex {
  float x, y;
  Rgba8 colour;
};

constexpr const char* kProjection = R"(
uniform vec2 u_scale;
uniform vec2 u_offset;
vec4 project(vec2 p_m) { return vec4(p_m * u_scale + u_offset, 0.0, 1.0); }
)";

// What the instanced shaders (discs and robots) share: each instance is a quad of corners around its centre
// (metres), or one point when the driver draws points that big.
constexpr const char* kInstanced = R"(
layout(location = 0) in vec2 a_corner;
layout(location = 1) in vec2 a_centre;
uniform bool u_points;
)";

constexpr const char* kDiscVertex = R"(
layout(location = 2) in vec4 a_fill;
layout(location = 3) in vec4 a_outline;
layout(location = 4) in float a_lift_px;
uniform float u_radius_m, u_min_px, u_ppm;
out vec2 v_local_px;
out vec4 v_fill;
out vec4 v_outline;
flat out float v_r_px;
void main() {
  float r_px = max(u_radius_m * u_ppm, u_min_px);
  float ext = r_px + 1.0;
  vec2 centre = a_centre + vec2(a_lift_px) / u_ppm;
  if (u_points) {
    gl_Position = project(centre);
    gl_PointSize = 2.0 * ext;
  } else {
    gl_Position = project(centre + a_corner * ext / u_ppm);
  }
  v_local_px = a_corner * ext;
  v_fill = a_fill;
  v_outline = a_outline;
  v_r_px = r_px;
}
)";

constexpr const char* kDiscFragment = R"(
in vec2 v_local_px;
in vec4 v_fill;
in vec4 v_outline;
flat in float v_r_px;
uniform float u_outline_px;
uniform bool u_points;
out vec4 o_colour;
void main() {
  // A point's coordinate runs over its square; its y goes down, which a disc does not mind.
  float d = u_points ? length((gl_PointCoord * 2.0 - 1.0) * (v_r_px + 1.0)) : length(v_local_px);
  if (d > v_r_px) discard;
  vec4 c = d > v_r_px - u_outline_px ? v_outline : v_fill;
  if (c.a == 0.0) discard;
  o_colour = c;
}
)";

// A robot in its own frame (x forward, y to the left), as draw_robot in snapshot.cpp: the body with its
// outline, the heading, the held puck at the scoop centre g, and the U-shaped gripper around g open to the
// front, on top; its proportions are the scene style's (robot_shape_glsl).
constexpr const char* kRobotVertex = R"(
layout(location = 2) in vec2 a_heading;
layout(location = 3) in float a_flags;
uniform vec4 u_geom;  // R, r_puck, scoop reach, gripper half gap
uniform float u_ppm, u_min_px;
out vec2 v_local_m;
flat out float v_k;
flat out float v_flags;
flat out vec2 v_heading;
void main() {
  float R = u_geom.x, rp = u_geom.y, gx = u_geom.z, hg = u_geom.w;
  float k = max(1.0, u_min_px / (R * u_ppm));
  float m = 3.0 / (u_ppm * k);
  v_k = k;
  v_flags = a_flags;
  v_heading = a_heading;
  if (u_points) {
    // One point per robot, a square around its centre wide enough for the gripper in any direction.
    float reach = gx + kGripperArm * rp + m;
    gl_Position = project(a_centre);
    gl_PointSize = 2.0 * reach * k * u_ppm;
    v_local_m = vec2(0.0);
    return;
  }
  vec2 lo = vec2(-R - m, -max(R, hg) - m), hi = vec2(gx + kGripperArm * rp + m, max(R, hg) + m);
  vec2 local = mix(lo, hi, a_corner * 0.5 + 0.5);
  vec2 world = a_centre + k * vec2(a_heading.x * local.x - a_heading.y * local.y,
                                   a_heading.y * local.x + a_heading.x * local.y);
  gl_Position = project(world);
  v_local_m = local;
}
)";

constexpr const char* kRobotFragment = R"(
in vec2 v_local_m;
flat in float v_k;
flat in float v_flags;
flat in vec2 v_heading;
uniform vec4 u_geom;
uniform float u_ppm;
uniform bool u_points;
uniform vec3 u_body, u_outline, u_gripper, u_puck, u_puck_outline;
out vec4 o_colour;
float segment(vec2 p, vec2 a, vec2 b) {
  vec2 ab = b - a;
  float t = clamp(dot(p - a, ab) / dot(ab, ab), 0.0, 1.0);
  return length(p - a - t * ab);
}
void main() {
  float R = u_geom.x, rp = u_geom.y, gx = u_geom.z, hg = u_geom.w;
  float px = 1.0 / (u_ppm * v_k);
  vec2 p = v_local_m;
  if (u_points) {
    float m = 3.0 / (u_ppm * v_k);
    vec2 q = (gl_PointCoord * 2.0 - 1.0) * vec2(1.0, -1.0) * (gx + kGripperArm * rp + m);  // y up, as the arena
    p = vec2(v_heading.x * q.x + v_heading.y * q.y, -v_heading.y * q.x + v_heading.x * q.y);
  }
  float arm = kGripperArm * rp;
  float du = p.x >= gx ? min(segment(p, vec2(gx, hg), vec2(gx + arm, hg)), segment(p, vec2(gx, -hg), vec2(gx + arm, -hg)))
                       : abs(length(p - vec2(gx, 0.0)) - hg);
  bool holding = mod(v_flags, 2.0) >= 1.0;
  float dp = length(p - vec2(gx, 0.0));
  float r = length(p);
  vec3 c;
  if (du <= 1.5 * px) c = u_gripper;
  else if (holding && dp <= rp) c = dp > rp - 1.0 * px ? u_puck_outline : u_puck;
  else if (segment(p, vec2(kHeadingFrom * R, 0.0), vec2(kHeadingTo * R, 0.0)) <= 1.1 * px) c = u_outline;
  else if (r <= R - 0.8 * px) c = u_body;
  else if (r <= R + 0.8 * px) c = u_outline;
  else discard;
  o_colour = vec4(c, 1.0);
}
)";

// Trails: one line segment per robot and pair of consecutive samples, read from a buffer texture holding
// the ring of samples (slot-major), fading with age. No vertex attributes: everything from gl_VertexID.
constexpr const char* kTrailVertex = R"(
uniform samplerBuffer u_xy;
uniform int u_robots, u_slots, u_head, u_count;
out float v_alpha;
void main() {
  int segment = gl_VertexID / 2;
  int age = segment / u_robots + (gl_VertexID % 2);
  int robot = segment % u_robots;
  int slot = (u_head - age + u_slots) % u_slots;
  vec2 p = texelFetch(u_xy, slot * u_robots + robot).xy;
  gl_Position = project(p);
  v_alpha = 0.55 * (1.0 - float(age) / float(u_count - 1));
}
)";

constexpr const char* kTrailFragment = R"(
in float v_alpha;
uniform vec3 u_colour;
out vec4 o_colour;
void main() { o_colour = vec4(u_colour, v_alpha); }
)";

// The processor's image of the small pucks, one texel per pixel of the viewport.
constexpr const char* kImageVertex = R"(
layout(location = 0) in vec2 a_corner;
uniform vec4 u_rect;  // the viewport in clip coordinates: x0, y0, x1, y1
out vec2 v_uv;
void main() {
  vec2 t = a_corner * 0.5 + 0.5;
  gl_Position = vec4(mix(u_rect.xy, u_rect.zw, t), 0.0, 1.0);
  v_uv = vec2(t.x, 1.0 - t.y);  // the image's first row is the viewport's top
}
)";

constexpr const char* kImageFragment = R"(
in vec2 v_uv;
uniform sampler2D u_image;
out vec4 o_colour;
void main() {
  vec4 c = texture(u_image, v_uv);
  if (c.a == 0.0) discard;
  o_colour = c;
}
)";

// A disc into the image (pixels y down), by the rule the disc shader follows: a pixel whose centre lies
// within the radius, in the outline's colour when within `outline_px` of the rim.
void splat(std::vector<std::uint32_t>& image, int w, int h, double cx, double cy, double r, std::uint32_t fill,
           std::uint32_t edge, double outline_px) {
  const int x0 = std::max(0, static_cast<int>(std::floor(cx - r))), x1 = std::min(w - 1, static_cast<int>(cx + r));
  const int y0 = std::max(0, static_cast<int>(std::floor(cy - r))), y1 = std::min(h - 1, static_cast<int>(cy + r));
  const double r2 = r * r, inner = std::max(0.0, r - outline_px), inner2 = inner * inner;
  for (int y = y0; y <= y1; ++y) {
    const double dy = y + 0.5 - cy;
    std::uint32_t* row = image.data() + static_cast<std::size_t>(y) * w;
    for (int x = x0; x <= x1; ++x) {
      const double dx = x + 0.5 - cx, d2 = dx * dx + dy * dy;
      if (d2 <= r2) row[x] = d2 > inner2 ? edge : fill;
    }
  }
}

std::uint32_t packed(Rgb c) {
  return std::uint32_t{c.r} | (std::uint32_t{c.g} << 8) | (std::uint32_t{c.b} << 16) | 0xff000000u;
}

constexpr const char* kSolidVertex = R"(
layout(location = 0) in vec2 a_position;
layout(location = 1) in vec4 a_colour;
out vec4 v_colour;
void main() { gl_Position = project(a_position); v_colour = a_colour; }
)";

constexpr const char* kSolidFragment = R"(
in vec4 v_colour;
out vec4 o_colour;
void main() { o_colour = v_colour; }
)";

// Throws with the driver's log unless `status` of the shader or program `id` is set (glGetShaderiv with
// glGetShaderInfoLog, or glGetProgramiv with glGetProgramInfoLog).
template <class GetIv, class GetLog>
void check_built(GLuint id, GLenum status, GetIv get_iv, GetLog get_log, const std::string& failure) {
  GLint ok = 0;
  get_iv(id, status, &ok);
  if (ok) return;
  char log[2048];
  get_log(id, sizeof log, nullptr, log);
  throw std::runtime_error(fmt::format("OpenGL: {}: {}", failure, log));
}

GLuint compile(GLenum kind, const std::string& source, const char* name) {
  const GLuint shader = glCreateShader(kind);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  check_built(shader, GL_COMPILE_STATUS, glGetShaderiv, glGetShaderInfoLog,
              fmt::format("the {} shader does not compile", name));
  return shader;
}

// The scene style's proportions of a robot, as every shader sees them (the processor's drawing reads the same).
std::string robot_shape_glsl() {
  return fmt::format("const float kHeadingFrom = {:.6f}, kHeadingTo = {:.6f}, kGripperArm = {:.6f};\n", kHeadingFrom,
                     kHeadingTo, kGripperArm);
}

// `prelude`: what the vertex shader takes from kProjection and kInstanced.
GLuint link(const char* vertex, const char* fragment, const char* name, const std::string& prelude) {
  const std::string header = "#version 330 core\n" + robot_shape_glsl();
  const GLuint vs = compile(GL_VERTEX_SHADER, header + prelude + vertex, name);
  const GLuint fs = compile(GL_FRAGMENT_SHADER, header + fragment, name);
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  check_built(program, GL_LINK_STATUS, glGetProgramiv, glGetProgramInfoLog,
              fmt::format("the {} program does not link", name));
  return program;
}

void set_rgb(GLint location, Rgb c) { glUniform3f(location, c.r / 255.0f, c.g / 255.0f, c.b / 255.0f); }

// A wedge (circular sector) around (x, y) from angle a0 to a1 as triangles.
void wedge(std::vector<SolidVertex>& out, double x, double y, double radius, double a0, double a1, Rgba8 colour) {
  constexpr int kSegments = 24;
  for (int k = 0; k < kSegments; ++k) {
    const double t0 = a0 + (a1 - a0) * k / kSegments, t1 = a0 + (a1 - a0) * (k + 1) / kSegments;
    out.push_back({static_cast<float>(x), static_cast<float>(y), colour});
    out.push_back({static_cast<float>(x + radius * std::cos(t0)), static_cast<float>(y + radius * std::sin(t0)), colour});
    out.push_back({static_cast<float>(x + radius * std::cos(t1)), static_cast<float>(y + radius * std::sin(t1)), colour});
  }
}

// A line from a to b, `width_m` wide, as two triangles.
void line(std::vector<SolidVertex>& out, double ax, double ay, double bx, double by, double width_m, Rgba8 colour) {
  const double dx = bx - ax, dy = by - ay, len = std::hypot(dx, dy);
  if (len <= 0.0) return;
  const double nx = -dy / len * 0.5 * width_m, ny = dx / len * 0.5 * width_m;
  const SolidVertex a0{static_cast<float>(ax + nx), static_cast<float>(ay + ny), colour};
  const SolidVertex a1{static_cast<float>(ax - nx), static_cast<float>(ay - ny), colour};
  const SolidVertex b0{static_cast<float>(bx + nx), static_cast<float>(by + ny), colour};
  const SolidVertex b1{static_cast<float>(bx - nx), static_cast<float>(by - ny), colour};
  out.insert(out.end(), {a0, a1, b0, b0, a1, b1});
}

void rect(std::vector<SolidVertex>& out, double x0, double y0, double x1, double y1, Rgba8 colour) {
  const SolidVertex a{static_cast<float>(x0), static_cast<float>(y0), colour},
      b{static_cast<float>(x1), static_cast<float>(y0), colour}, c{static_cast<float>(x1), static_cast<float>(y1), colour},
      d{static_cast<float>(x0), static_cast<float>(y1), colour};
  out.insert(out.end(), {a, b, c, a, c, d});
}

}  // namespace

ArenaRenderer::ArenaRenderer() {
  const std::string instanced_prelude = std::string(kProjection) + kInstanced;
  disc_.id = link(kDiscVertex, kDiscFragment, "disc", instanced_prelude);
  robot_.id = link(kRobotVertex, kRobotFragment, "robot", instanced_prelude);
  trail_.id = link(kTrailVertex, kTrailFragment, "trail", kProjection);
  solid_.id = link(kSolidVertex, kSolidFragment, "solid", kProjection);
  image_.id = link(kImageVertex, kImageFragment, "image", "");
  glGenTextures(1, &image_tex_id_);
  glBindTexture(GL_TEXTURE_2D, image_tex_id_);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  GLfloat range[2] = {1.0f, 1.0f};
  glGetFloatv(GL_POINT_SIZE_RANGE, range);
  max_point_px_ = range[1];

  const float quad[] = {-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1};
  glGenBuffers(1, &quad_vbo_);
  glBindBuffer(GL_ARRAY_BUFFER, quad_vbo_);
  glBufferData(GL_ARRAY_BUFFER, sizeof quad, quad, GL_STATIC_DRAW);

  auto corner = [&]() {
    glBindBuffer(GL_ARRAY_BUFFER, quad_vbo_);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
  };
  auto attribute = [](GLuint index, GLint size, GLenum type, GLboolean normalise, GLsizei stride, std::size_t at) {
    glEnableVertexAttribArray(index);
    glVertexAttribPointer(index, size, type, normalise, stride, reinterpret_cast<const void*>(at));
    glVertexAttribDivisor(index, 1);
  };

  // A vertex array of the quad's corners and a buffer of per-instance attributes, bound for their layout.
  auto instanced = [&](GLuint& vao, GLuint& vbo) {
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    corner();
    glGenBuffers(1, &vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
  };
  instanced(disc_vao_, disc_vbo_);
  attribute(1, 2, GL_FLOAT, GL_FALSE, sizeof(DiscInstance), offsetof(DiscInstance, x));
  attribute(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(DiscInstance), offsetof(DiscInstance, fill));
  attribute(3, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(DiscInstance), offsetof(DiscInstance, outline));
  attribute(4, 1, GL_FLOAT, GL_FALSE, sizeof(DiscInstance), offsetof(DiscInstance, lift_px));

  instanced(robot_vao_, robot_vbo_);
  attribute(1, 2, GL_FLOAT, GL_FALSE, sizeof(RobotInstance), offsetof(RobotInstance, x));
  attribute(2, 2, GL_FLOAT, GL_FALSE, sizeof(RobotInstance), offsetof(RobotInstance, c));
  attribute(3, 1, GL_FLOAT, GL_FALSE, sizeof(RobotInstance), offsetof(RobotInstance, flags));

  glGenVertexArrays(1, &trail_vao_);
  glGenBuffers(1, &trail_tbo_);
  glGenTextures(1, &trail_tex_id_);

  glGenVertexArrays(1, &solid_vao_);
  glBindVertexArray(solid_vao_);
  glGenBuffers(1, &solid_vbo_);
  glBindBuffer(GL_ARRAY_BUFFER, solid_vbo_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(SolidVertex), reinterpret_cast<const void*>(0));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(SolidVertex),
                        reinterpret_cast<const void*>(offsetof(SolidVertex, colour)));
  glBindVertexArray(0);
}

ArenaRenderer::~ArenaRenderer() {
  for (GLuint b : {quad_vbo_, disc_vbo_, robot_vbo_, trail_tbo_, solid_vbo_}) glDeleteBuffers(1, &b);
  for (GLuint a : {disc_vao_, robot_vao_, trail_vao_, solid_vao_}) glDeleteVertexArrays(1, &a);
  glDeleteTextures(1, &trail_tex_id_);
  glDeleteTextures(1, &image_tex_id_);
  for (Program* p : {&disc_, &robot_, &trail_, &solid_, &image_}) glDeleteProgram(p->id);
}

void ArenaRenderer::upload(GLuint buffer, const void* data, std::size_t bytes, std::size_t& capacity) {
  glBindBuffer(GL_ARRAY_BUFFER, buffer);
  // Orphan and refill: the driver need not wait for the previous frame's draw to finish with the buffer.
  if (bytes > capacity) capacity = std::max(bytes, 2 * capacity);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(capacity), nullptr, GL_STREAM_DRAW);
  if (bytes > 0) glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), data);
}

void ArenaRenderer::draw_instances(GLuint vao, GLuint vbo, const void* data, std::size_t count, std::size_t bytes,
                                   std::size_t& capacity, bool points) {
  upload(vbo, data, count * bytes, capacity);
  glBindVertexArray(vao);
  if (points)
    glDrawArraysInstanced(GL_POINTS, 0, 1, static_cast<GLsizei>(count));
  else
    glDrawArraysInstanced(GL_TRIANGLES, 0, 6, static_cast<GLsizei>(count));
}

void ArenaRenderer::draw(const Scenario& s, const World& w, const PuckScene& pucks, const Trails* trails,
                         const ViewTransform& view, int fb_w, int fb_h, const DrawOptions& options) {
  const double ppm = view.px_per_m;
  const float sx = static_cast<float>(2.0 * ppm / fb_w), sy = static_cast<float>(2.0 * ppm / fb_h);
  const float ox = static_cast<float>(2.0 * (view.viewport_x + 0.5 * view.viewport_w - view.centre_x_m * ppm) / fb_w - 1.0);
  const float oy =
      static_cast<float>(1.0 - 2.0 * (view.viewport_y + 0.5 * view.viewport_h + view.centre_y_m * ppm) / fb_h);
  auto use = [&](const Program& p) {
    glUseProgram(p.id);
    glUniform2f(p.uniform("u_scale"), sx, sy);
    glUniform2f(p.uniform("u_offset"), ox, oy);
  };
  const int vx = static_cast<int>(view.viewport_x), vw = static_cast<int>(view.viewport_w);
  const int vy_gl = fb_h - static_cast<int>(view.viewport_y + view.viewport_h), vh = static_cast<int>(view.viewport_h);
  glViewport(0, 0, fb_w, fb_h);
  glEnable(GL_SCISSOR_TEST);
  glScissor(vx, vy_gl, vw, vh);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glEnable(GL_PROGRAM_POINT_SIZE);
  glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);

  const double W = s.arena.width_m, H = s.arena.height_m, px = 1.0 / ppm;
  const std::vector<SolidVertex>* solid = nullptr;
  std::vector<SolidVertex> tris;
  auto draw_solid = [&](const std::vector<SolidVertex>& v) {
    if (v.empty()) return;
    use(solid_);
    upload(solid_vbo_, v.data(), v.size() * sizeof(SolidVertex), solid_capacity_);
    glBindVertexArray(solid_vao_);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(v.size()));
  };
  (void)solid;

  // The floor.
  rect(tris, 0.0, 0.0, W, H, rgba(kFloorColour));
  draw_solid(tris);

  // The selected robot's concentration sectors, to the walls and clipped to the arena, as in the snapshots.
  const SectorOverlay& so = options.sectors;
  const bool sectors = so.robot >= 0 && so.robot < static_cast<int>(w.robots.size());
  const double half = 0.5 * s.sensors.sector_width_deg * kDegToRad;
  if (sectors) {
    const Robot& r = w.robots[so.robot];
    tris.clear();
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    const double far = std::hypot(W, H);
    for (int k = 0; k < kSectors; ++k) {
      const double c = r.theta_rad + s.sensors.sector_centres_deg[k] * kDegToRad;
      wedge(tris, r.x_m, r.y_m, far, c - half, c + half, rgba(kConcentrationColour, k % 2 == 0 ? 0.07 : 0.03));
      const Rgba8 edge = k + 1 == so.goal_sector ? rgba(kGoalColour, 0.9) : rgba(kConcentrationColour, 0.45);
      const double width = (k + 1 == so.goal_sector ? 2.5 : 0.8) * px;
      line(tris, r.x_m, r.y_m, r.x_m + far * std::cos(c - half), r.y_m + far * std::sin(c - half), width, edge);
      line(tris, r.x_m, r.y_m, r.x_m + far * std::cos(c + half), r.y_m + far * std::sin(c + half), width, edge);
    }
    const int ax0 = std::max(vx, static_cast<int>(std::floor(view.x_px(0.0))));
    const int ax1 = std::min(vx + vw, static_cast<int>(std::ceil(view.x_px(W))));
    const int ay0 = std::max(static_cast<int>(view.viewport_y), static_cast<int>(std::floor(view.y_px(H))));
    const int ay1 = std::min(static_cast<int>(view.viewport_y + view.viewport_h), static_cast<int>(std::ceil(view.y_px(0.0))));
    if (ax1 > ax0 && ay1 > ay0) {
      glScissor(ax0, fb_h - ay1, ax1 - ax0, ay1 - ay0);
      draw_solid(tris);
      glScissor(vx, vy_gl, vw, vh);
    }
    glDisable(GL_BLEND);
  }

  // Halos and pucks through the disc program.
  // A disc is one point when the driver draws points that big: a point costs a software rasteriser (Mesa's
  // llvmpipe) a fraction of the two triangles of a quad, and 100,000 pucks are mostly a few pixels wide.
  auto draw_discs = [&](const std::vector<DiscInstance>& d, double radius_m, double min_px, double outline_px) {
    if (d.empty()) return;
    use(disc_);
    const double size_px = 2.0 * (std::max(radius_m * ppm, min_px) + 1.0);
    const bool points = size_px <= max_point_px_;
    glUniform1i(disc_.uniform("u_points"), points ? 1 : 0);
    glUniform1f(disc_.uniform("u_radius_m"), static_cast<float>(radius_m));
    glUniform1f(disc_.uniform("u_min_px"), static_cast<float>(min_px));
    glUniform1f(disc_.uniform("u_ppm"), static_cast<float>(ppm));
    glUniform1f(disc_.uniform("u_outline_px"), static_cast<float>(outline_px));
    draw_instances(disc_vao_, disc_vbo_, d.data(), d.size(), sizeof(DiscInstance), disc_capacity_, points);
  };
  // Only what can be seen is sent: at a close zoom most of a big arena is off screen.
  const double x_lo = view.x_m(view.viewport_x), x_hi = view.x_m(view.viewport_x + view.viewport_w);
  const double y_hi = view.y_m(view.viewport_y), y_lo = view.y_m(view.viewport_y + view.viewport_h);
  auto visible = [&](double x, double y, double margin_m) {
    return x >= x_lo - margin_m && x <= x_hi + margin_m && y >= y_lo - margin_m && y <= y_hi + margin_m;
  };
  const double puck_margin = s.measure.cluster_distance_m + 20.0 * px;
  const double rp = s.pucks.radius_m;
  const double puck_px = std::max(rp * ppm, kMinPuckPx);
  std::vector<DiscInstance> discs;
  // The processor's image over the viewport, one texel a pixel (its clear texels discarded).
  auto draw_image = [&](int iw, int ih) {
    glUseProgram(image_.id);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, image_tex_id_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    if (iw != image_w_ || ih != image_h_) {
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, iw, ih, 0, GL_RGBA, GL_UNSIGNED_BYTE, pixels_.data());
      image_w_ = iw;
      image_h_ = ih;
    } else {
      glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, iw, ih, GL_RGBA, GL_UNSIGNED_BYTE, pixels_.data());
    }
    glUniform1i(image_.uniform("u_image"), 0);
    glUniform4f(image_.uniform("u_rect"), static_cast<float>(2.0 * vx / fb_w - 1.0),
                static_cast<float>(2.0 * vy_gl / fb_h - 1.0),
                static_cast<float>(2.0 * (vx + vw) / fb_w - 1.0), static_cast<float>(2.0 * (vy_gl + vh) / fb_h - 1.0));
    glBindVertexArray(disc_vao_);  // its first attribute is the quad's corners
    glDrawArrays(GL_TRIANGLES, 0, 6);
  };
  auto draw_trails = [&]() {
    if (options.trails && trails != nullptr && trails->filled >= 2 && trails->robots > 0) {
      glEnable(GL_BLEND);
      glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
      use(trail_);
      glBindBuffer(GL_TEXTURE_BUFFER, trail_tbo_);
      const std::size_t bytes = trails->xy.size() * sizeof(float);
      if (bytes != trail_capacity_) {
        glBufferData(GL_TEXTURE_BUFFER, static_cast<GLsizeiptr>(bytes), trails->xy.data(), GL_STREAM_DRAW);
        trail_capacity_ = bytes;
      } else {
        glBufferSubData(GL_TEXTURE_BUFFER, 0, static_cast<GLsizeiptr>(bytes), trails->xy.data());
      }
      glActiveTexture(GL_TEXTURE0);
      glBindTexture(GL_TEXTURE_BUFFER, trail_tex_id_);
      glTexBuffer(GL_TEXTURE_BUFFER, GL_RG32F, trail_tbo_);
      glUniform1i(trail_.uniform("u_xy"), 0);
      glUniform1i(trail_.uniform("u_robots"), trails->robots);
      glUniform1i(trail_.uniform("u_slots"), trails->slots);
      glUniform1i(trail_.uniform("u_head"), trails->head);
      glUniform1i(trail_.uniform("u_count"), trails->filled);
      set_rgb(trail_.uniform("u_colour"), kTrailColour);
      glBindVertexArray(trail_vao_);
      glDrawArrays(GL_LINES, 0, 2 * (trails->filled - 1) * trails->robots);
      glDisable(GL_BLEND);
    }

  };
  if (puck_px <= kSplatMaxPx) {
    // Far out: the halos and pucks into one image by the processor, then the trails over them.
    const int iw = vw, ih = vh;
    pixels_.assign(static_cast<std::size_t>(iw) * ih, 0u);
    const double ox_px = view.viewport_x, oy_px = view.viewport_y;
    if (options.halos) {
      const double halo_px = 0.5 * s.measure.cluster_distance_m * ppm;
      for (const PuckDraw& d : pucks.floor) {
        if (d.colour < 0 || !visible(w.puck_x[d.puck], w.puck_y[d.puck], puck_margin)) continue;
        const std::uint32_t c = packed(halo_colour(d.colour));
        splat(pixels_, iw, ih, view.x_px(w.puck_x[d.puck]) - ox_px, view.y_px(w.puck_y[d.puck]) - oy_px, halo_px, c, c, 0.0);
      }
    }
    for (const PuckDraw& d : pucks.floor) {
      if (!visible(w.puck_x[d.puck], w.puck_y[d.puck], puck_margin)) continue;
      const Rgb fill = cluster_colour(d.colour);
      const Rgb edge = puck_outline(fill);
      const double lift = kStackLiftPx * d.lift;
      splat(pixels_, iw, ih, view.x_px(w.puck_x[d.puck]) - ox_px + lift, view.y_px(w.puck_y[d.puck]) - oy_px - lift,
            puck_px, packed(fill), packed(edge), puck_px >= 3.0 ? 1.0 : 0.0);
    }
    draw_image(iw, ih);
    draw_trails();
  } else {
    discs.reserve(pucks.floor.size());
    if (options.halos) {
      for (const PuckDraw& d : pucks.floor) {
        if (d.colour < 0 || !visible(w.puck_x[d.puck], w.puck_y[d.puck], puck_margin)) continue;
        const Rgba8 c = rgba(halo_colour(d.colour));
        discs.push_back({static_cast<float>(w.puck_x[d.puck]), static_cast<float>(w.puck_y[d.puck]), c, c, 0.0f});
      }
      draw_discs(discs, 0.5 * s.measure.cluster_distance_m, 0.0, 0.0);
    }
    draw_trails();
    // Floor pucks: a stack's coins lifted by 2.5 px each, as in the snapshots.
    discs.clear();
    for (const PuckDraw& d : pucks.floor) {
      if (!visible(w.puck_x[d.puck], w.puck_y[d.puck], puck_margin)) continue;
      const Rgb fill = cluster_colour(d.colour);
      const Rgb edge = puck_outline(fill);
      discs.push_back({static_cast<float>(w.puck_x[d.puck]), static_cast<float>(w.puck_y[d.puck]), rgba(fill),
                       rgba(edge), static_cast<float>(kStackLiftPx * d.lift)});
    }
    draw_discs(discs, rp, kMinPuckPx, puck_px >= 3.0 ? 1.0 : 0.0);
  }

  // Walls outside the floor, so that the floor is exactly the arena.
  tris.clear();
  const double t = kWallPx * px;
  const Rgba8 wall = rgba(kWallColour);
  rect(tris, -t, -t, W + t, 0.0, wall);
  rect(tris, -t, H, W + t, H + t, wall);
  rect(tris, -t, 0.0, 0.0, H, wall);
  rect(tris, W, 0.0, W + t, H, wall);
  // The selected robot's IR sectors (reach R + ir_range), filled when they see a wall or a robot.
  if (sectors) {
    const Robot& r = w.robots[so.robot];
    draw_solid(tris);
    tris.clear();
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    for (int k = 0; k < kSectors; ++k) {
      const double c = r.theta_rad + s.sensors.sector_centres_deg[k] * kDegToRad;
      const bool seen = so.obstacle[k];
      wedge(tris, r.x_m, r.y_m, w.derived.ir_reach_m, c - half, c + half,
            rgba(seen ? kIrSeeing : kIrIdle, seen ? 0.35 : 0.10));
      const Rgba8 edge = rgba(seen ? kIrSeeing : kIrIdle, 0.6);
      for (double a : {c - half, c + half})
        line(tris, r.x_m, r.y_m, r.x_m + w.derived.ir_reach_m * std::cos(a), r.y_m + w.derived.ir_reach_m * std::sin(a),
             0.8 * px, edge);
    }
    draw_solid(tris);
    glDisable(GL_BLEND);
  } else {
    draw_solid(tris);
  }

  // Robots.
  std::vector<RobotInstance> robots;
  robots.reserve(w.robots.size());
  const double robot_k = std::max(1.0, kMinRobotPx / (s.robots.radius_m * ppm));
  const double robot_reach = robot_k * (w.derived.scoop_reach_m + kGripperArm * rp) + 3.0 * px;
  const double robot_px = robot_k * s.robots.radius_m * ppm;
  if (robot_px <= kSplatRobotPx) {
    // Far out: every robot into an image by the processor, its parts as the robot shader draws them.
    const int iw = vw, ih = vh;
    pixels_.assign(static_cast<std::size_t>(iw) * ih, 0u);
    const double scale = robot_k * ppm;  // pixels per metre of the robot's own geometry
    const double g = w.derived.scoop_reach_m * scale, hg = (rp + kGripperGapM) * scale, arm = kGripperArm * rp * scale;
    const std::uint32_t body = packed(kRobotColour), outline = packed(kRobotOutline), grip = packed(kGripperColour);
    auto plot = [&](double x, double y, std::uint32_t c) {
      const int ix = static_cast<int>(std::floor(x)), iy = static_cast<int>(std::floor(y));
      if (ix >= 0 && iy >= 0 && ix < iw && iy < ih) pixels_[static_cast<std::size_t>(iy) * iw + ix] = c;
    };
    for (const Robot& r : w.robots) {
      if (!visible(r.x_m, r.y_m, robot_reach)) continue;
      const double cx = view.x_px(r.x_m) - view.viewport_x, cy = view.y_px(r.y_m) - view.viewport_y;
      const double ux = r.cos_theta, uy = -r.sin_theta, nx = -uy, ny = ux;  // forward and left, y down
      // The body's outline band of 1.6 px, thinner on a tiny robot so that its body still shows.
      const double band = std::min(1.6, 0.3 * robot_px);
      splat(pixels_, iw, ih, cx, cy, robot_px + 0.5 * band, body, outline, band);
      for (double d = kHeadingFrom * robot_px; d <= kHeadingTo * robot_px; d += 0.5)
        plot(cx + ux * d, cy + uy * d, outline);
      const double gx = cx + ux * g, gy = cy + uy * g;
      if (r.held_puck >= 0)
        splat(pixels_, iw, ih, gx, gy, rp * scale, packed(kSingletonColour), packed(kSingletonOutline),
              rp * scale >= 3.0 ? 1.0 : 0.0);
      for (double d = 0.0; d <= arm; d += 0.5)
        for (double side : {1.0, -1.0}) plot(gx + ux * d + nx * hg * side, gy + uy * d + ny * hg * side, grip);
      const double steps = std::max(4.0, std::numbers::pi * hg / 0.5);
      for (double k = 0; k <= steps; ++k) {
        const double a = 0.5 * std::numbers::pi + std::numbers::pi * k / steps;  // the half ring behind g
        plot(gx + (ux * std::cos(a) + nx * std::sin(a)) * hg, gy + (uy * std::cos(a) + ny * std::sin(a)) * hg, grip);
      }
    }
    draw_image(iw, ih);
  }
  for (const Robot& r : w.robots)
    if (robot_px > kSplatRobotPx && visible(r.x_m, r.y_m, robot_reach))
      robots.push_back({static_cast<float>(r.x_m), static_cast<float>(r.y_m), static_cast<float>(r.cos_theta),
                        static_cast<float>(r.sin_theta), r.held_puck >= 0 ? 1.0f : 0.0f});
  if (!robots.empty()) {
    use(robot_);
    const bool points = 2.0 * robot_reach * ppm <= max_point_px_;
    glUniform1i(robot_.uniform("u_points"), points ? 1 : 0);
    glUniform4f(robot_.uniform("u_geom"), static_cast<float>(s.robots.radius_m), static_cast<float>(rp),
                static_cast<float>(w.derived.scoop_reach_m), static_cast<float>(rp + kGripperGapM));
    glUniform1f(robot_.uniform("u_ppm"), static_cast<float>(ppm));
    glUniform1f(robot_.uniform("u_min_px"), static_cast<float>(kMinRobotPx));
    set_rgb(robot_.uniform("u_body"), kRobotColour);
    set_rgb(robot_.uniform("u_outline"), kRobotOutline);
    set_rgb(robot_.uniform("u_gripper"), kGripperColour);
    set_rgb(robot_.uniform("u_puck"), kSingletonColour);
    set_rgb(robot_.uniform("u_puck_outline"), kSingletonOutline);
    draw_instances(robot_vao_, robot_vbo_, robots.data(), robots.size(), sizeof(RobotInstance), robot_capacity_,
                   points);
  }

  // The selected robot's ring.
  if (options.selected >= 0 && options.selected < static_cast<int>(w.robots.size())) {
    const Robot& r = w.robots[options.selected];
    const Rgba8 none{0, 0, 0, 0};
    discs.assign(1, {static_cast<float>(r.x_m), static_cast<float>(r.y_m), none, rgba(kSelectionColour), 0.0f});
    const double radius = std::max(s.robots.radius_m * ppm, kMinRobotPx) + 5.0;
    draw_discs(discs, radius * px, 0.0, 3.0);
  }
  glBindVertexArray(0);
  glUseProgram(0);
  glDisable(GL_SCISSOR_TEST);
}

}  // namespace stigmergy::view
