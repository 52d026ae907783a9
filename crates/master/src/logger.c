/* FMI 2.0 logger callback of the rijke co-simulation master.
 *
 * fmi2CallbackLogger is a printf-like variadic function. Stable Rust cannot define one, so this
 * shim formats the message with vsnprintf and hands the result to the Rust function
 * rijke_master_log_message (src/master/instance.rs), which never unwinds. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

void rijke_master_log_message(void *env, const char *instance_name, int status,
                              const char *category, const char *message);

void rijke_master_logger(void *env, const char *instance_name, int status,
                         const char *category, const char *message, ...) {
    char small[1024];
    char *buf = small;
    char *heap = NULL;
    int n;
    va_list args;

    if (message == NULL) {
        rijke_master_log_message(env, instance_name, status, category, "");
        return;
    }
    va_start(args, message);
    n = vsnprintf(small, sizeof small, message, args);
    va_end(args);
    if (n < 0) {
        buf = "(logger: message could not be formatted)";
    } else if ((size_t)n >= sizeof small) {
        heap = (char *)malloc((size_t)n + 1);
        if (heap != NULL) {
            va_start(args, message);
            vsnprintf(heap, (size_t)n + 1, message, args);
            va_end(args);
            buf = heap;
        }
        /* else: keep the truncated message in small */
    }
    rijke_master_log_message(env, instance_name, status, category, buf);
    free(heap);
}
