// An X server of the test's own (Xvfb, with Mesa's software OpenGL behind GLX), for the viewer's tests: the
// suite runs on machines with no display, and two tests in parallel each get a free display number
// (Xvfb -displayfd picks it and reports it), so no two collide.
#pragma once

#include <string>

namespace stigmergy::testing {

class Xvfb {
 public:
  Xvfb();
  ~Xvfb();
  Xvfb(const Xvfb&) = delete;
  Xvfb& operator=(const Xvfb&) = delete;
  bool ok() const { return pid_ > 0 && !display_.empty(); }
  const std::string& display() const { return display_; }  // ":N"
  const std::string& error() const { return error_; }

 private:
  int pid_ = -1;
  std::string display_;
  std::string error_;
};

}  // namespace stigmergy::testing
