// Whether an X display can be opened (Debian's VTK renders through X/GLX and
// aborts without one). Kept apart: Xlib's macros (Bool, Status, None) clash with Qt.
#include <X11/Xlib.h>

namespace jw::report {

bool canOpenXDisplay(const char* name) {
  Display* d = XOpenDisplay(name);
  if (!d) return false;
  XCloseDisplay(d);
  return true;
}

}  // namespace jw::report
