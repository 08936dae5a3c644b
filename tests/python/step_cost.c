/* One FMU binary's step through either of its two C APIs: instantiate, initialize, then
   n master steps (set every input, do a 1 ms step, get every output), and print the last
   outputs in hex. Under callgrind the instructions per step are (Ir(n) - Ir(0)) / n;
   test_fmi3.py compares the two standards' figures of the same binary, and runs the
   aarch64 build of this program under qemu on the archive's aarch64 binary.

   usage: step_cost <library> <2|3> <guid or token> <n> <input vrs> <input values> <output vrs>
   (the lists comma-separated) */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2FunctionTypes.h"
#include "fmi3FunctionTypes.h"

#define MAX 256

static size_t parse_vrs(const char *s, unsigned int *out) {
    size_t n = 0;
    for (char *end; *s && n < MAX; s = *end ? end + 1 : end) out[n++] = (unsigned int)strtoul(s, &end, 10);
    return n;
}

static size_t parse_values(const char *s, double *out) {
    size_t n = 0;
    for (char *end; *s && n < MAX; s = *end ? end + 1 : end) out[n++] = strtod(s, &end);
    return n;
}

static void logger2(fmi2ComponentEnvironment e, fmi2String name, fmi2Status s, fmi2String c, fmi2String m, ...) {
    (void)e; (void)name; (void)c;
    if (s >= fmi2Error) fprintf(stderr, "FMU: %s\n", m);
}

static void logger3(fmi3InstanceEnvironment e, fmi3Status s, fmi3String c, fmi3String m) {
    (void)e; (void)c;
    if (s >= fmi3Error) fprintf(stderr, "FMU: %s\n", m);
}

#define SYM(type, name) type *name = (type *)dlsym(lib, #name); if (!name) { fprintf(stderr, "no %s\n", #name); return 2; }
#define CHECK(call) if ((call) != 0) { fprintf(stderr, "%s failed\n", #call); return 1; }

int main(int argc, char **argv) {
    if (argc != 8) { fprintf(stderr, "usage: step_cost <library> <2|3> <token> <n> <in vrs> <in values> <out vrs>\n"); return 2; }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "%s\n", dlerror()); return 2; }
    long n = atol(argv[4]);
    unsigned int in_vr[MAX], out_vr[MAX];
    double in[MAX], out[MAX];
    size_t n_in = parse_vrs(argv[5], in_vr), n_out = parse_vrs(argv[7], out_vr);
    if (parse_values(argv[6], in) != n_in) { fprintf(stderr, "as many values as input vrs\n"); return 2; }
    const double h = 1e-3;
    if (argv[2][0] == '2') {
        SYM(fmi2InstantiateTYPE, fmi2Instantiate) SYM(fmi2SetupExperimentTYPE, fmi2SetupExperiment)
        SYM(fmi2EnterInitializationModeTYPE, fmi2EnterInitializationMode)
        SYM(fmi2ExitInitializationModeTYPE, fmi2ExitInitializationMode) SYM(fmi2SetRealTYPE, fmi2SetReal)
        SYM(fmi2GetRealTYPE, fmi2GetReal) SYM(fmi2DoStepTYPE, fmi2DoStep) SYM(fmi2FreeInstanceTYPE, fmi2FreeInstance)
        fmi2CallbackFunctions callbacks = {logger2, calloc, free, NULL, NULL};
        fmi2Component c = fmi2Instantiate("cost", fmi2CoSimulation, argv[3], "", &callbacks, fmi2False, fmi2False);
        if (!c) return 1;
        CHECK(fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0))
        CHECK(fmi2EnterInitializationMode(c))
        CHECK(fmi2SetReal(c, in_vr, n_in, in))
        CHECK(fmi2ExitInitializationMode(c))
        for (long k = 0; k < n; k++) {
            CHECK(fmi2SetReal(c, in_vr, n_in, in))
            CHECK(fmi2DoStep(c, (double)k * h, h, fmi2True))
            CHECK(fmi2GetReal(c, out_vr, n_out, out))
        }
        fmi2FreeInstance(c);
    } else {
        SYM(fmi3InstantiateCoSimulationTYPE, fmi3InstantiateCoSimulation)
        SYM(fmi3EnterInitializationModeTYPE, fmi3EnterInitializationMode)
        SYM(fmi3ExitInitializationModeTYPE, fmi3ExitInitializationMode) SYM(fmi3SetFloat64TYPE, fmi3SetFloat64)
        SYM(fmi3GetFloat64TYPE, fmi3GetFloat64) SYM(fmi3DoStepTYPE, fmi3DoStep) SYM(fmi3FreeInstanceTYPE, fmi3FreeInstance)
        fmi3Instance c = fmi3InstantiateCoSimulation("cost", argv[3], "", fmi3False, fmi3False, fmi3False, fmi3False,
                                                     NULL, 0, NULL, logger3, NULL);
        if (!c) return 1;
        CHECK(fmi3EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0))
        CHECK(fmi3SetFloat64(c, in_vr, n_in, in, n_in))
        CHECK(fmi3ExitInitializationMode(c))
        fmi3Boolean event, terminate, early;
        fmi3Float64 last;
        for (long k = 0; k < n; k++) {
            CHECK(fmi3SetFloat64(c, in_vr, n_in, in, n_in))
            CHECK(fmi3DoStep(c, (double)k * h, h, fmi3True, &event, &terminate, &early, &last))
            CHECK(fmi3GetFloat64(c, out_vr, n_out, out, n_out))
        }
        fmi3FreeInstance(c);
    }
    /* the outputs after the last step, exactly: a run on another platform compares bits */
    for (size_t i = 0; i < n_out; i++) printf("%a\n", out[i]);
    return 0;
}
