/* Linked into every executable of the sanitizer build (-DJW_SANITIZE=ON, top
 * CMakeLists.txt) and nowhere else: dlclose() keeps the library mapped.
 *
 * LeakSanitizer checks for leaks at exit and names each frame's module from
 * the libraries mapped then. Mesa's software driver (swrast_dri.so, closed with
 * the X display) and OpenMPI's components (mca_*.so, closed in MPI_Finalize)
 * are unloaded before that, so their own leaks come out as "<unknown module>"
 * and no suppression in tests/lsan.supp can name them. With the library still
 * mapped, what its globals still point to is not a leak (Mesa's), and the rest
 * is reported under its name and suppressed as third-party (OpenMPI's). */
int dlclose(void* handle) {
  (void)handle;
  return 0;
}
