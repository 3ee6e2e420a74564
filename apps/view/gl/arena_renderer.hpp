// The arena in OpenGL 3.3, drawn as the snapshots draw it (src/render/snapshot.cpp): floor and walls, each
// cluster's halo, pucks coloured by cluster with stacks as offset coins, fading trails, the selected robot's
// sectors, and robots with heading, U-shaped gripper and held puck. Every kind of thing is one instanced draw
// call (a quad per instance, its shape cut out in the fragment shader), so that 10,000 robots and 100,000
// pucks are a handful of calls and a few megabytes of instance data per frame.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "view/gl/gl.hpp"
#include "view/model/live_run.hpp"
#include "view/model/scene.hpp"

namespace stigmergy::view {

struct SectorOverlay {
  int robot = -1;                               // -1: none drawn
  std::array<bool, kSectors> obstacle{};        // IR bits (filled red when seeing)
  std::array<double, kSectors> concentration{};  // D_i: the wedges to the walls, labelled N_i
  int goal_sector = 0;                          // 1..5, outlined; 0 none
};

struct DrawOptions {
  bool trails = true;
  bool halos = true;
  int selected = -1;
  SectorOverlay sectors;
};

class ArenaRenderer {
 public:
  ArenaRenderer();
  ~ArenaRenderer();
  ArenaRenderer(const ArenaRenderer&) = delete;
  ArenaRenderer& operator=(const ArenaRenderer&) = delete;

  // Draws into the current framebuffer of `fb_w` x `fb_h` pixels (the window's), clipped to the view's
  // viewport. `trails` may be null (a replay has none).
  void draw(const Scenario& s, const World& w, const PuckScene& pucks, const Trails* trails, const ViewTransform& view,
            int fb_w, int fb_h, const DrawOptions& options);

 private:
  struct Program {
    GLuint id = 0;
    // A uniform's location, asked of the driver at each draw (a few dozen a frame: nothing beside the draws).
    GLint uniform(const char* name) const { return glGetUniformLocation(id, name); }
  };
  void upload(GLuint buffer, const void* data, std::size_t bytes, std::size_t& capacity);
  // `count` instances of `bytes` each from `data` through the vertex array `vao` of the bound program: one point
  // each, or the two triangles of a quad each.
  void draw_instances(GLuint vao, GLuint vbo, const void* data, std::size_t count, std::size_t bytes,
                      std::size_t& capacity, bool points);

  Program disc_, robot_, trail_, solid_, image_;
  GLuint image_tex_id_ = 0;
  int image_w_ = 0, image_h_ = 0;
  std::vector<std::uint32_t> pixels_;
  float max_point_px_ = 1.0f;
  GLuint quad_vbo_ = 0;
  GLuint disc_vao_ = 0, disc_vbo_ = 0;
  GLuint robot_vao_ = 0, robot_vbo_ = 0;
  GLuint trail_vao_ = 0, trail_tbo_ = 0, trail_tex_id_ = 0;
  GLuint solid_vao_ = 0, solid_vbo_ = 0;
  std::size_t disc_capacity_ = 0, robot_capacity_ = 0, trail_capacity_ = 0, solid_capacity_ = 0;
  std::vector<float> disc_data_, robot_data_, solid_data_;
};

}  // namespace stigmergy::view
