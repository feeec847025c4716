/* The fmi2CallbackLogger of the FMI 2 importer (the only C of the crate; see build.rs for why).
 *
 * FMI 2.0 declares the logger as
 *   void logger(fmi2ComponentEnvironment env, fmi2String instanceName, fmi2Status status,
 *               fmi2String category, fmi2String message, ...);
 * where `message` is a printf format and the variadic arguments are its values. This function formats the
 * message with vsnprintf (any length: it measures first, on a copy of the argument list) and hands the text
 * to the Rust sink stored in the environment, which the importer passes as componentEnvironment.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

typedef void (*biped_cosim_log_sink)(void *ctx, const char *instance_name, int status,
                                     const char *category, const char *message);

/* Layout shared with `LogEnv` in ffi.rs (#[repr(C)]). */
typedef struct {
    biped_cosim_log_sink sink;
    void *ctx;
} biped_cosim_log_env;

void biped_cosim_fmi2_logger(void *env, const char *instance_name, int status, const char *category,
                             const char *message, ...) {
    biped_cosim_log_env *e = (biped_cosim_log_env *)env;
    if (e == NULL || e->sink == NULL) {
        return;
    }
    if (message == NULL) {
        e->sink(e->ctx, instance_name, status, category, "(NULL message)");
        return;
    }
    va_list args, copy;
    va_start(args, message);
    va_copy(copy, args);
    int n = vsnprintf(NULL, 0, message, args);
    va_end(args);
    char *buffer = n >= 0 ? (char *)malloc((size_t)n + 1) : NULL;
    if (buffer == NULL) {
        /* Unformattable or out of memory: pass the format itself rather than lose the message. */
        va_end(copy);
        e->sink(e->ctx, instance_name, status, category, message);
        return;
    }
    vsnprintf(buffer, (size_t)n + 1, message, copy);
    va_end(copy);
    e->sink(e->ctx, instance_name, status, category, buffer);
    free(buffer);
}
