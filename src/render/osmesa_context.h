// A headless OpenGL context through OSMesa (software rendering: no X server, no GPU).
#pragma once

#include <memory>
#include <stdexcept>
#include <vector>

namespace semsafe::render {

struct RenderError : std::runtime_error { using std::runtime_error::runtime_error; };

class OsMesaContext {
 public:
  OsMesaContext(int width, int height);   // creates and makes current; throws RenderError
  ~OsMesaContext();
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;
  void make_current();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace semsafe::render
