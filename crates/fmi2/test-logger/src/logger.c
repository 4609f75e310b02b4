/* A C-variadic fmi2CallbackLogger for tests of crate fmi2.
 * Like a real importer it applies printf formatting to (message, ...), so a
 * message passed as data ("%s", msg) arrives literally and anything else shows. */
#include <stdarg.h>
#include <stdio.h>

typedef void (*record_fn)(void *sink, const char *instance, int status,
                          const char *category, const char *message);

/* The component environment is a Rust `Sink`, whose first field is this. */
struct sink_head { record_fn record; };

void fmi2_test_logger(void *env, const char *instance, int status,
                      const char *category, const char *message, ...) {
    char buf[4096];
    va_list ap;
    if (env == NULL) return;
    va_start(ap, message);
    if (message == NULL) buf[0] = 0;
    else vsnprintf(buf, sizeof buf, message, ap);
    va_end(ap);
    ((struct sink_head *)env)->record(env, instance, status, category, buf);
}
