/* Linked into the executables of `make test-asan` only (test-asan.sh).
 *
 * Mesa loads its software driver (swrast_dri.so) for EGL and GLX and
 * unloads it again when the display is closed, before LeakSanitizer scans
 * the heap at exit. The blocks that the driver's globals still point to
 * then look leaked (112 bytes in 2 blocks after `csmfrac render`), and
 * with the module unmapped LSan can name neither it nor a function, so no
 * suppression could match them. With dlclose() a no-op every library stays
 * mapped: its globals stay roots, the false report goes, and leak checking
 * stays on for everything else. An executable's own definition comes first
 * in symbol lookup, so it also replaces the call inside libEGL_mesa. */
int dlclose(void *handle) {
  (void)handle;
  return 0;
}
