#pragma once
// The OpenGL surface format VTK needs inside QOpenGLWidget. Must be set as the default
// before QApplication is constructed (the app and the GUI tests both call this).
namespace jw::ui {
void setDefaultSurfaceFormat();
}
