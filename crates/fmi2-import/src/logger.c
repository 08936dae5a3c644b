/* The FMI 2.0 logger is a C variadic function, which stable Rust cannot define: this shim
 * formats the message into a stack buffer with vsnprintf (no heap) and hands the text to
 * the Rust sink named in the component environment. */
#include <stdarg.h>
#include <stdio.h>

typedef void (*import_log_sink)(void *user, int status, const char *category, const char *message);

struct import_log_env {
    import_log_sink sink;
    void *user;
};

void fmi2_import_logger(void *env, const char *instance, int status, const char *category,
                         const char *format, ...) {
    char message[4096];
    va_list args;
    (void)instance;
    va_start(args, format);
    vsnprintf(message, sizeof message, format ? format : "", args);
    va_end(args);
    struct import_log_env *e = env;
    if (e && e->sink) {
        e->sink(e->user, status, category ? category : "", message);
    }
}
