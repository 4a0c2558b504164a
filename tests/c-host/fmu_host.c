/*
 * A foreign importer of the FMU binaries, in plain C so that nothing of the Rust side (types,
 * unwinding, allocator) helps the binary along: it loads the library with dlopen or
 * LoadLibrary, resolves all 34 FMI 2.0 functions by name and drives one co-simulation life
 * cycle the way a master would.
 *
 *   fmu_host BINARY GUID OUT [--int VR=VALUE]... [--out VR]... [--steps N] [--step-size H]
 *
 * Sequence: instantiate, setup experiment, initialization with the given integer parameters, N steps of H seconds
 * (default 1200 of 1/51200 s). A third of the way in, the FMU state is taken and serialized;
 * the next STATE_STEPS steps are run three times (straight on, after fmi2SetFMUstate, and after
 * fmi2DeSerializeFMUstate of the bytes) and must agree bit for bit before the run goes on.
 * After fmi2Terminate a call in the wrong state (fmi2DoStep) must return fmi2Error, leave the
 * process alive and the outputs readable; then the states and the instance are freed.
 *
 * OUT receives one line per step and output: "step vr bits value" with the IEEE 754 bits in
 * hex, so that runs on other platforms can be compared bit for bit or within a tolerance.
 * Exit status 0 only if every call returned what the standard asks for.
 */
#include "host_common.h"

/* The FMI 2.0 types this host needs, as fmi2TypesPlatform.h and fmi2FunctionTypes.h define
 * them (the standard headers are not vendored: the host checks the ABI, not a copy of it). */
typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Byte;
typedef const char *fmi2String;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;

typedef struct {
    void (*logger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String,
                   ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(fmi2ComponentEnvironment, fmi2Status);
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

/* All 34 functions of fmi2Functions.h for co-simulation; each must be exported. */
static const char *const FUNCTION_NAMES[] = {
    "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate",
    "fmi2FreeInstance", "fmi2SetupExperiment", "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset", "fmi2GetReal",
    "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal", "fmi2SetInteger",
    "fmi2SetBoolean", "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate",
    "fmi2FreeFMUstate", "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate", "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives", "fmi2DoStep",
    "fmi2CancelStep", "fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus", "fmi2GetStringStatus",
};
#define FUNCTION_COUNT (sizeof FUNCTION_NAMES / sizeof FUNCTION_NAMES[0])

typedef struct {
    const char *(*GetTypesPlatform)(void);
    const char *(*GetVersion)(void);
    fmi2Component (*Instantiate)(fmi2String, fmi2Type, fmi2String, fmi2String,
                                 const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
    void (*FreeInstance)(fmi2Component);
    fmi2Status (*SetupExperiment)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean,
                                  fmi2Real);
    fmi2Status (*EnterInitializationMode)(fmi2Component);
    fmi2Status (*ExitInitializationMode)(fmi2Component);
    fmi2Status (*Terminate)(fmi2Component);
    fmi2Status (*GetReal)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *);
    fmi2Status (*SetInteger)(fmi2Component, const fmi2ValueReference *, size_t,
                             const fmi2Integer *);
    fmi2Status (*GetFMUstate)(fmi2Component, fmi2FMUstate *);
    fmi2Status (*SetFMUstate)(fmi2Component, fmi2FMUstate);
    fmi2Status (*FreeFMUstate)(fmi2Component, fmi2FMUstate *);
    fmi2Status (*SerializedFMUstateSize)(fmi2Component, fmi2FMUstate, size_t *);
    fmi2Status (*SerializeFMUstate)(fmi2Component, fmi2FMUstate, fmi2Byte *, size_t);
    fmi2Status (*DeSerializeFMUstate)(fmi2Component, const fmi2Byte *, size_t, fmi2FMUstate *);
    fmi2Status (*DoStep)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
} Api;

#define MAX_VALUES 64
#define STATE_STEPS 200

static void expect(fmi2Status got, fmi2Status want, const char *call) {
    if (got != want) fail("%s returned status %d, expected %d", call, (int)got, (int)want);
}

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    (void)env;
    va_list args;
    va_start(args, message);
    fprintf(stderr, "[%s %s status %d] ", instance ? instance : "?", category ? category : "?",
            (int)status);
    vfprintf(stderr, message, args);
    fputc('\n', stderr);
    va_end(args);
}

/* Steps [first, first + count) from t = first * h, reading the outputs after each step into
 * values[(step - first) * n_out ...] when values is given, and writing them to out when given. */
static int run_steps(const Api *api, fmi2Component c, long first, long count, double h,
                     const fmi2ValueReference *outputs, size_t n_out, double *values,
                     FILE *out) {
    double row[MAX_VALUES];
    for (long i = first; i < first + count; i++) {
        fmi2Status s = api->DoStep(c, (double)i * h, h, 1);
        if (s != fmi2OK) {
            fail("fmi2DoStep at step %ld returned %d", i, (int)s);
            return -1;
        }
        if (n_out > 0 && api->GetReal(c, outputs, n_out, row) != fmi2OK) {
            fail("fmi2GetReal after step %ld", i);
            return -1;
        }
        for (size_t k = 0; k < n_out; k++) {
            if (values) values[(size_t)(i - first) * n_out + k] = row[k];
            if (out)
                fprintf(out, "%ld %u %016" PRIx64 " %.17g\n", i + 1, outputs[k], bits_of(row[k]),
                        row[k]);
        }
    }
    return 0;
}

int main(int argc, char **argv) {
    if (argc < 4) {
        fprintf(stderr,
                "usage: %s BINARY GUID OUT [--int VR=VALUE]... [--out VR]... [--steps N] "
                "[--step-size H]\n",
                argv[0]);
        return 2;
    }
    const char *binary = argv[1], *guid = argv[2], *out_path = argv[3];
    fmi2ValueReference int_vrs[MAX_VALUES], outputs[MAX_VALUES];
    fmi2Integer int_values[MAX_VALUES];
    size_t n_int = 0, n_out = 0;
    long steps = 1200;
    double h = 1.0 / 51200.0;
    for (int i = 4; i < argc; i++) {
        if (i + 1 >= argc) {
            fprintf(stderr, "fmu_host: %s needs a value\n", argv[i]);
            return 2;
        }
        const char *value = argv[++i];
        unsigned vr;
        int v;
        if (!strcmp(argv[i - 1], "--int") && n_int < MAX_VALUES &&
            sscanf(value, "%u=%d", &vr, &v) == 2) {
            int_vrs[n_int] = vr;
            int_values[n_int++] = v;
        } else if (!strcmp(argv[i - 1], "--out") && n_out < MAX_VALUES &&
                   sscanf(value, "%u", &vr) == 1) {
            outputs[n_out++] = vr;
        } else if (!strcmp(argv[i - 1], "--steps") && sscanf(value, "%ld", &steps) == 1) {
        } else if (!strcmp(argv[i - 1], "--step-size") && sscanf(value, "%lf", &h) == 1) {
        } else {
            fprintf(stderr, "fmu_host: bad argument %s %s\n", argv[i - 1], value);
            return 2;
        }
    }
    long state_at = steps / 3;
    if (state_at + STATE_STEPS > steps) {
        fprintf(stderr, "fmu_host: --steps must be at least %d\n", 3 * STATE_STEPS);
        return 2;
    }

    library_t lib = load_exporting_all(binary, FUNCTION_NAMES, FUNCTION_COUNT);
    if (!lib) return 1;
    Api api;
    api.GetTypesPlatform = (const char *(*)(void))resolve(lib, "fmi2GetTypesPlatform");
    api.GetVersion = (const char *(*)(void))resolve(lib, "fmi2GetVersion");
    *(void **)&api.Instantiate = resolve(lib, "fmi2Instantiate");
    *(void **)&api.FreeInstance = resolve(lib, "fmi2FreeInstance");
    *(void **)&api.SetupExperiment = resolve(lib, "fmi2SetupExperiment");
    *(void **)&api.EnterInitializationMode = resolve(lib, "fmi2EnterInitializationMode");
    *(void **)&api.ExitInitializationMode = resolve(lib, "fmi2ExitInitializationMode");
    *(void **)&api.Terminate = resolve(lib, "fmi2Terminate");
    *(void **)&api.GetReal = resolve(lib, "fmi2GetReal");
    *(void **)&api.SetInteger = resolve(lib, "fmi2SetInteger");
    *(void **)&api.GetFMUstate = resolve(lib, "fmi2GetFMUstate");
    *(void **)&api.SetFMUstate = resolve(lib, "fmi2SetFMUstate");
    *(void **)&api.FreeFMUstate = resolve(lib, "fmi2FreeFMUstate");
    *(void **)&api.SerializedFMUstateSize = resolve(lib, "fmi2SerializedFMUstateSize");
    *(void **)&api.SerializeFMUstate = resolve(lib, "fmi2SerializeFMUstate");
    *(void **)&api.DeSerializeFMUstate = resolve(lib, "fmi2DeSerializeFMUstate");
    *(void **)&api.DoStep = resolve(lib, "fmi2DoStep");

    if (strcmp(api.GetVersion(), "2.0") || strcmp(api.GetTypesPlatform(), "default"))
        fail("fmi2GetVersion/fmi2GetTypesPlatform: %s/%s", api.GetVersion(),
             api.GetTypesPlatform());

    FILE *out = fopen(out_path, "w");
    if (!out) {
        fprintf(stderr, "fmu_host: FAILED: cannot write %s\n", out_path);
        library_close(lib);
        return 1;
    }
    fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    fmi2Component c = api.Instantiate("host", fmi2CoSimulation, guid, NULL, &callbacks, 0, 0);
    if (!c) {
        fail("fmi2Instantiate returned NULL");
        fclose(out);
        library_close(lib);
        return 1;
    }
    double *straight = NULL, *replay = NULL;
    fmi2FMUstate state = NULL, restored = NULL;
    fmi2Byte *bytes = NULL;
    expect(api.SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2OK, "fmi2SetupExperiment");
    expect(api.EnterInitializationMode(c), fmi2OK, "fmi2EnterInitializationMode");
    if (n_int > 0)
        expect(api.SetInteger(c, int_vrs, n_int, int_values), fmi2OK, "fmi2SetInteger");
    expect(api.ExitInitializationMode(c), fmi2OK, "fmi2ExitInitializationMode");
    if (failures) goto done;

    if (run_steps(&api, c, 0, state_at, h, outputs, n_out, NULL, out)) goto done;
    size_t size = 0;
    expect(api.GetFMUstate(c, &state), fmi2OK, "fmi2GetFMUstate");
    expect(api.SerializedFMUstateSize(c, state, &size), fmi2OK, "fmi2SerializedFMUstateSize");
    bytes = malloc(size ? size : 1);
    straight = malloc(sizeof(double) * STATE_STEPS * (n_out ? n_out : 1));
    replay = malloc(sizeof(double) * STATE_STEPS * (n_out ? n_out : 1));
    if (!bytes || !straight || !replay) {
        fail("out of memory");
        goto done;
    }
    expect(api.SerializeFMUstate(c, state, bytes, size), fmi2OK, "fmi2SerializeFMUstate");
    if (failures) goto done;
    if (run_steps(&api, c, state_at, STATE_STEPS, h, outputs, n_out, straight, NULL)) goto done;

    expect(api.SetFMUstate(c, state), fmi2OK, "fmi2SetFMUstate");
    if (run_steps(&api, c, state_at, STATE_STEPS, h, outputs, n_out, replay, NULL)) goto done;
    if (!same_bits(straight, replay, STATE_STEPS * n_out))
        fail("the steps after fmi2SetFMUstate differ from the first run");

    expect(api.DeSerializeFMUstate(c, bytes, size, &restored), fmi2OK,
           "fmi2DeSerializeFMUstate");
    expect(api.SetFMUstate(c, restored), fmi2OK, "fmi2SetFMUstate (deserialized)");
    if (failures) goto done;
    if (run_steps(&api, c, state_at, STATE_STEPS, h, outputs, n_out, replay, out)) goto done;
    if (!same_bits(straight, replay, STATE_STEPS * n_out))
        fail("the steps after fmi2DeSerializeFMUstate differ from the first run");
    if (run_steps(&api, c, state_at + STATE_STEPS, steps - state_at - STATE_STEPS, h, outputs,
                  n_out, NULL, out))
        goto done;

    expect(api.Terminate(c), fmi2OK, "fmi2Terminate");
    double last[MAX_VALUES], after[MAX_VALUES];
    if (n_out) expect(api.GetReal(c, outputs, n_out, last), fmi2OK, "fmi2GetReal");
    expect(api.DoStep(c, (double)steps * h, h, 1), fmi2Error,
           "fmi2DoStep after fmi2Terminate (wrong state)");
    if (n_out) {
        expect(api.GetReal(c, outputs, n_out, after), fmi2OK,
               "fmi2GetReal after the refused call");
        if (!same_bits(last, after, n_out)) fail("the refused fmi2DoStep changed the outputs");
    }

done:
    if (restored) expect(api.FreeFMUstate(c, &restored), fmi2OK, "fmi2FreeFMUstate");
    if (state) expect(api.FreeFMUstate(c, &state), fmi2OK, "fmi2FreeFMUstate");
    api.FreeInstance(c);
    free(bytes);
    free(straight);
    free(replay);
    if (fclose(out)) fail("writing %s", out_path);
    library_close(lib);
    if (failures) {
        fprintf(stderr, "fmu_host: %d check(s) failed for %s\n", failures, binary);
        return 1;
    }
    printf("fmu_host: OK %s: %ld steps of %g s, %zu outputs, state restored and deserialized "
           "bit-identically, wrong-state call refused\n",
           binary, steps, h, n_out);
    return 0;
}
