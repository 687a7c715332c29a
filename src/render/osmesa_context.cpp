#include "render/osmesa_context.h"

#include <GL/osmesa.h>

namespace semsafe::render {

struct OsMesaContext::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> buffer;   // the default framebuffer; MuJoCo draws into its own FBO
  int width = 0, height = 0;
};

OsMesaContext::OsMesaContext(int width, int height) : impl_(std::make_unique<Impl>()) {
  impl_->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!impl_->ctx) throw RenderError("OSMesa: cannot create a rendering context");
  impl_->width = width;
  impl_->height = height;
  impl_->buffer.resize(static_cast<size_t>(width) * height * 4);
  make_current();
}

OsMesaContext::~OsMesaContext() {
  if (impl_->ctx) OSMesaDestroyContext(impl_->ctx);
}

void OsMesaContext::make_current() {
  if (!OSMesaMakeCurrent(impl_->ctx, impl_->buffer.data(), GL_UNSIGNED_BYTE, impl_->width, impl_->height))
    throw RenderError("OSMesa: cannot make the context current");
}

}  // namespace semsafe::render
