/* The FMI 2.0 logger is a C variadic function, which stable Rust cannot define: this shim
 * formats the message with vsnprintf and hands the finished text to Rust. */
#include <stdarg.h>
#include <stdio.h>

typedef void (*bench_log_sink)(void *user, const char *instance, int status, const char *category,
                               const char *message);

struct bench_log_env {
    bench_log_sink sink;
    void *user;
};

void bench_fmi2_logger(void *env, const char *instance, int status, const char *category,
                       const char *format, ...) {
    char message[4096];
    va_list args;
    va_start(args, format);
    vsnprintf(message, sizeof message, format ? format : "", args);
    va_end(args);
    struct bench_log_env *e = env;
    if (e && e->sink) {
        e->sink(e->user, instance ? instance : "", status, category ? category : "", message);
    }
}
