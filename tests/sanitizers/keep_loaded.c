/* Linked into every executable of the ASan build (tools/test-sanitize), nowhere else: a dlclose
 * that keeps the library loaded.
 *
 * Why: eglTerminate (EglContext's destructor) dlcloses Mesa's driver, swrast_dri.so, long before
 * the process exits. LeakSanitizer looks at the heap at exit; by then two 56-byte blocks the
 * driver callocs (swrast_dri.so+0xb8edaf and +0xb8edd3 in Debian 12's Mesa 22.3.6, a function
 * with no symbol in the stripped driver; the blocks point at each other) are no longer reachable
 * from the driver's globals, which are gone, and are reported as "indirect leaks" whose only
 * frame is "<unknown module>". A suppression matches module, function or file names, and an
 * unloaded module has none, so none can name them (every `nebula render` of the CLI tier failed
 * on this). With the driver still mapped at exit its globals point at those blocks and nothing is
 * reported: no suppression is needed for them at all.
 *
 * Nothing else changes: a library's destructors run at exit instead of at dlclose, and a leak of
 * ours is reported as before (this hides no memory, it only keeps the driver's globals there). */
int dlclose(void* handle)
{
    (void)handle;
    return 0;
}
