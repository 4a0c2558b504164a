/*
 * A foreign importer of the FMI 3.0 binaries, in plain C (the FMI 2.0 one is fmu_host.c; both
 * share host_common.h): it loads the library with dlopen or LoadLibrary, resolves all 75
 * FMI 3.0 functions by name and drives one co-simulation life cycle with sample blocks the
 * way a master would.
 *
 *   fmu_host3 BINARY TOKEN OUT [--int VR=VALUE]... [--out VR]... [--array VR]... [--count VR]
 *             [--length N] [--steps K] [--step-size H]
 *
 * Sequence: instantiate (co-simulation, no event mode), initialization with the given Int32
 * parameters, K steps of H seconds (default 9 of 0.01 s, one block of N = 512 samples each),
 * reading after each step the Int32 --count, the Float64 scalars --out and all Float64 arrays
 * --array (N values each) in one fmi3GetFloat64 call. A third of the way in, the FMU state is
 * taken and serialized; the next STATE_STEPS steps are run three times (straight on, after
 * fmi3SetFMUState, after fmi3DeserializeFMUState of the bytes) and must agree bit for bit.
 * After fmi3Terminate a call in the wrong state (fmi3DoStep) must return fmi3Error with a
 * logged reason, leave the process alive and the outputs readable; fmi3Reset must make the
 * instance usable again (its first step equals the first run's bit for bit); then the states
 * and the instance are freed.
 *
 * OUT receives one line per step and value: "step key bits value", key = the value reference
 * for scalars and "vr:index" for array elements, with the IEEE 754 bits in hex, so that runs
 * on other platforms can be compared bit for bit or within a tolerance.
 * Exit status 0 only if every call returned what the standard asks for.
 */
#include <stdbool.h>

#include "host_common.h"

/* The FMI 3.0 types this host needs, as fmi3PlatformTypes.h and fmi3FunctionTypes.h define
 * them (the standard headers are not vendored: the host checks the ABI, not a copy of it).
 * fmi3Boolean is C99 bool, one byte. */
typedef void *fmi3Instance;
typedef void *fmi3InstanceEnvironment;
typedef void *fmi3FMUState;
typedef uint32_t fmi3ValueReference;
typedef double fmi3Float64;
typedef int32_t fmi3Int32;
typedef bool fmi3Boolean;
typedef uint8_t fmi3Byte;
typedef const char *fmi3String;
typedef enum { fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal } fmi3Status;

typedef void (*fmi3LogMessageCallback)(fmi3InstanceEnvironment, fmi3Status, fmi3String,
                                       fmi3String);

/* All 75 functions of fmi3Functions.h; each must be exported, also by a co-simulation FMU. */
static const char *const FUNCTION_NAMES[] = {
    "fmi3GetVersion", "fmi3SetDebugLogging", "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation", "fmi3InstantiateScheduledExecution", "fmi3FreeInstance",
    "fmi3EnterInitializationMode", "fmi3ExitInitializationMode", "fmi3Terminate", "fmi3Reset",
    "fmi3EnterConfigurationMode", "fmi3ExitConfigurationMode", "fmi3EnterEventMode",
    "fmi3GetFloat32", "fmi3SetFloat32", "fmi3GetFloat64", "fmi3SetFloat64", "fmi3GetInt8",
    "fmi3SetInt8", "fmi3GetUInt8", "fmi3SetUInt8", "fmi3GetInt16", "fmi3SetInt16",
    "fmi3GetUInt16", "fmi3SetUInt16", "fmi3GetInt32", "fmi3SetInt32", "fmi3GetUInt32",
    "fmi3SetUInt32", "fmi3GetInt64", "fmi3SetInt64", "fmi3GetUInt64", "fmi3SetUInt64",
    "fmi3GetBoolean", "fmi3SetBoolean", "fmi3GetString", "fmi3SetString", "fmi3GetBinary",
    "fmi3SetBinary", "fmi3GetClock", "fmi3SetClock", "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies", "fmi3GetFMUState", "fmi3SetFMUState", "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize", "fmi3SerializeFMUState", "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative", "fmi3GetAdjointDerivative", "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction", "fmi3GetShiftDecimal", "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal", "fmi3SetIntervalFraction", "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction", "fmi3EvaluateDiscreteStates", "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode", "fmi3CompletedIntegratorStep", "fmi3SetTime",
    "fmi3SetContinuousStates", "fmi3GetContinuousStateDerivatives", "fmi3GetEventIndicators",
    "fmi3GetContinuousStates", "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators", "fmi3GetNumberOfContinuousStates", "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives", "fmi3DoStep", "fmi3ActivateModelPartition",
};
#define FUNCTION_COUNT (sizeof FUNCTION_NAMES / sizeof FUNCTION_NAMES[0])
typedef char function_count_is_75[FUNCTION_COUNT == 75 ? 1 : -1];

typedef struct {
    const char *(*GetVersion)(void);
    fmi3Instance (*InstantiateCoSimulation)(fmi3String, fmi3String, fmi3String, fmi3Boolean,
                                            fmi3Boolean, fmi3Boolean, fmi3Boolean,
                                            const fmi3ValueReference *, size_t,
                                            fmi3InstanceEnvironment, fmi3LogMessageCallback,
                                            void *);
    void (*FreeInstance)(fmi3Instance);
    fmi3Status (*EnterInitializationMode)(fmi3Instance, fmi3Boolean, fmi3Float64, fmi3Float64,
                                          fmi3Boolean, fmi3Float64);
    fmi3Status (*ExitInitializationMode)(fmi3Instance);
    fmi3Status (*Terminate)(fmi3Instance);
    fmi3Status (*Reset)(fmi3Instance);
    fmi3Status (*GetFloat64)(fmi3Instance, const fmi3ValueReference *, size_t, fmi3Float64 *,
                             size_t);
    fmi3Status (*GetInt32)(fmi3Instance, const fmi3ValueReference *, size_t, fmi3Int32 *,
                           size_t);
    fmi3Status (*SetInt32)(fmi3Instance, const fmi3ValueReference *, size_t, const fmi3Int32 *,
                           size_t);
    fmi3Status (*GetFMUState)(fmi3Instance, fmi3FMUState *);
    fmi3Status (*SetFMUState)(fmi3Instance, fmi3FMUState);
    fmi3Status (*FreeFMUState)(fmi3Instance, fmi3FMUState *);
    fmi3Status (*SerializedFMUStateSize)(fmi3Instance, fmi3FMUState, size_t *);
    fmi3Status (*SerializeFMUState)(fmi3Instance, fmi3FMUState, fmi3Byte *, size_t);
    fmi3Status (*DeserializeFMUState)(fmi3Instance, const fmi3Byte *, size_t, fmi3FMUState *);
    fmi3Status (*DoStep)(fmi3Instance, fmi3Float64, fmi3Float64, fmi3Boolean, fmi3Boolean *,
                         fmi3Boolean *, fmi3Boolean *, fmi3Float64 *);
} Api;

#define MAX_VALUES 64
#define STATE_STEPS 3

/* Errors the FMU logged with status fmi3Error in category logStatusError. */
static int logged_errors;

static void log_message(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                        fmi3String message) {
    (void)env;
    fprintf(stderr, "[%s status %d] %s\n", category ? category : "?", (int)status,
            message ? message : "?");
    if (status == fmi3Error && category && !strcmp(category, "logStatusError") && message &&
        message[0])
        logged_errors++;
}

static void expect(fmi3Status got, fmi3Status want, const char *call) {
    if (got != want) fail("%s returned status %d, expected %d", call, (int)got, (int)want);
}

/* What one run reads after each step. */
typedef struct {
    fmi3ValueReference outputs[MAX_VALUES], arrays[MAX_VALUES], count;
    size_t n_out, n_arrays, length;
    int has_count;
} Reads;

static size_t row_size(const Reads *r) { return (size_t)r->has_count + r->n_out + r->n_arrays * r->length; }

/* Steps [first, first + count) from t = first * h; after each step the values go to
 * values[(step - first) * row_size ...] when values is given, and to out when given. */
static int run_steps(const Api *api, fmi3Instance c, long first, long count, double h,
                     const Reads *r, double *row, double *values, FILE *out) {
    size_t n = row_size(r);
    for (long i = first; i < first + count; i++) {
        fmi3Boolean event = true, terminate = true, early = true;
        double t = (double)i * h, last = -1.0;
        fmi3Status s = api->DoStep(c, t, h, true, &event, &terminate, &early, &last);
        if (s != fmi3OK) {
            fail("fmi3DoStep at step %ld returned %d", i, (int)s);
            return -1;
        }
        if (event || terminate || early || last != t + h) {
            fail("fmi3DoStep at step %ld: out-arguments %d %d %d %.17g", i, event, terminate,
                 early, last);
            return -1;
        }
        size_t k = 0;
        if (r->has_count) {
            fmi3Int32 count_value = -1;
            if (api->GetInt32(c, &r->count, 1, &count_value, 1) != fmi3OK) {
                fail("fmi3GetInt32 of the count after step %ld", i);
                return -1;
            }
            row[k++] = (double)count_value;
        }
        if (r->n_out && api->GetFloat64(c, r->outputs, r->n_out, row + k, r->n_out) != fmi3OK) {
            fail("fmi3GetFloat64 of the scalars after step %ld", i);
            return -1;
        }
        k += r->n_out;
        if (r->n_arrays && api->GetFloat64(c, r->arrays, r->n_arrays, row + k,
                                           r->n_arrays * r->length) != fmi3OK) {
            fail("fmi3GetFloat64 of the arrays after step %ld", i);
            return -1;
        }
        if (values) memcpy(values + (size_t)(i - first) * n, row, n * sizeof *row);
        if (out) {
            k = 0;
            if (r->has_count) {
                fprintf(out, "%ld %u %016" PRIx64 " %.17g\n", i + 1, r->count, bits_of(row[k]),
                        row[k]);
                k++;
            }
            for (size_t j = 0; j < r->n_out; j++, k++)
                fprintf(out, "%ld %u %016" PRIx64 " %.17g\n", i + 1, r->outputs[j],
                        bits_of(row[k]), row[k]);
            for (size_t a = 0; a < r->n_arrays; a++)
                for (size_t j = 0; j < r->length; j++, k++)
                    fprintf(out, "%ld %u:%zu %016" PRIx64 " %.17g\n", i + 1, r->arrays[a], j,
                            bits_of(row[k]), row[k]);
        }
    }
    return 0;
}

static int initialize(const Api *api, fmi3Instance c, const fmi3ValueReference *int_vrs,
                      const fmi3Int32 *int_values, size_t n_int) {
    int before = failures;
    expect(api->EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0), fmi3OK,
           "fmi3EnterInitializationMode");
    if (n_int > 0)
        expect(api->SetInt32(c, int_vrs, n_int, int_values, n_int), fmi3OK, "fmi3SetInt32");
    expect(api->ExitInitializationMode(c), fmi3OK, "fmi3ExitInitializationMode");
    return failures != before;
}

int main(int argc, char **argv) {
    if (argc < 4) {
        fprintf(stderr,
                "usage: %s BINARY TOKEN OUT [--int VR=VALUE]... [--out VR]... [--array VR]... "
                "[--count VR] [--length N] [--steps K] [--step-size H]\n",
                argv[0]);
        return 2;
    }
    const char *binary = argv[1], *token = argv[2], *out_path = argv[3];
    fmi3ValueReference int_vrs[MAX_VALUES];
    fmi3Int32 int_values[MAX_VALUES];
    size_t n_int = 0;
    Reads r = {.length = 512};
    long steps = 9;
    double h = 0.01;
    for (int i = 4; i < argc; i++) {
        if (i + 1 >= argc) {
            fprintf(stderr, "fmu_host3: %s needs a value\n", argv[i]);
            return 2;
        }
        const char *flag = argv[i], *value = argv[++i];
        unsigned vr;
        int v;
        size_t n;
        if (!strcmp(flag, "--int") && n_int < MAX_VALUES && sscanf(value, "%u=%d", &vr, &v) == 2) {
            int_vrs[n_int] = vr;
            int_values[n_int++] = v;
        } else if (!strcmp(flag, "--out") && r.n_out < MAX_VALUES && sscanf(value, "%u", &vr) == 1) {
            r.outputs[r.n_out++] = vr;
        } else if (!strcmp(flag, "--array") && r.n_arrays < MAX_VALUES &&
                   sscanf(value, "%u", &vr) == 1) {
            r.arrays[r.n_arrays++] = vr;
        } else if (!strcmp(flag, "--count") && sscanf(value, "%u", &vr) == 1) {
            r.count = vr;
            r.has_count = 1;
        } else if (!strcmp(flag, "--length") && sscanf(value, "%zu", &n) == 1 && n > 0) {
            r.length = n;
        } else if (!strcmp(flag, "--steps") && sscanf(value, "%ld", &steps) == 1) {
        } else if (!strcmp(flag, "--step-size") && sscanf(value, "%lf", &h) == 1) {
        } else {
            fprintf(stderr, "fmu_host3: bad argument %s %s\n", flag, value);
            return 2;
        }
    }
    long state_at = steps / 3;
    if (state_at < 1 || state_at + STATE_STEPS > steps) {
        fprintf(stderr, "fmu_host3: --steps must be at least %d\n", 3 * STATE_STEPS);
        return 2;
    }

    library_t lib = load_exporting_all(binary, FUNCTION_NAMES, FUNCTION_COUNT);
    if (!lib) return 1;
    Api api;
    api.GetVersion = (const char *(*)(void))resolve(lib, "fmi3GetVersion");
    *(void **)&api.InstantiateCoSimulation = resolve(lib, "fmi3InstantiateCoSimulation");
    *(void **)&api.FreeInstance = resolve(lib, "fmi3FreeInstance");
    *(void **)&api.EnterInitializationMode = resolve(lib, "fmi3EnterInitializationMode");
    *(void **)&api.ExitInitializationMode = resolve(lib, "fmi3ExitInitializationMode");
    *(void **)&api.Terminate = resolve(lib, "fmi3Terminate");
    *(void **)&api.Reset = resolve(lib, "fmi3Reset");
    *(void **)&api.GetFloat64 = resolve(lib, "fmi3GetFloat64");
    *(void **)&api.GetInt32 = resolve(lib, "fmi3GetInt32");
    *(void **)&api.SetInt32 = resolve(lib, "fmi3SetInt32");
    *(void **)&api.GetFMUState = resolve(lib, "fmi3GetFMUState");
    *(void **)&api.SetFMUState = resolve(lib, "fmi3SetFMUState");
    *(void **)&api.FreeFMUState = resolve(lib, "fmi3FreeFMUState");
    *(void **)&api.SerializedFMUStateSize = resolve(lib, "fmi3SerializedFMUStateSize");
    *(void **)&api.SerializeFMUState = resolve(lib, "fmi3SerializeFMUState");
    *(void **)&api.DeserializeFMUState = resolve(lib, "fmi3DeserializeFMUState");
    *(void **)&api.DoStep = resolve(lib, "fmi3DoStep");

    if (strcmp(api.GetVersion(), "3.0")) fail("fmi3GetVersion: %s", api.GetVersion());

    FILE *out = fopen(out_path, "w");
    if (!out) {
        fprintf(stderr, "fmu_host: FAILED: cannot write %s\n", out_path);
        library_close(lib);
        return 1;
    }
    fmi3Instance c = api.InstantiateCoSimulation("host", token, NULL, false, false, false, false,
                                                 NULL, 0, NULL, log_message, NULL);
    if (!c) {
        fail("fmi3InstantiateCoSimulation returned NULL");
        fclose(out);
        library_close(lib);
        return 1;
    }
    size_t n = row_size(&r);
    double *row = malloc(sizeof(double) * (n ? n : 1));
    double *first = malloc(sizeof(double) * (n ? n : 1));
    double *straight = malloc(sizeof(double) * STATE_STEPS * (n ? n : 1));
    double *replay = malloc(sizeof(double) * STATE_STEPS * (n ? n : 1));
    fmi3FMUState state = NULL, restored = NULL;
    fmi3Byte *bytes = NULL;
    if (!row || !first || !straight || !replay) {
        fail("out of memory");
        goto done;
    }
    if (initialize(&api, c, int_vrs, int_values, n_int)) goto done;

    if (run_steps(&api, c, 0, 1, h, &r, row, first, out)) goto done;
    if (run_steps(&api, c, 1, state_at - 1, h, &r, row, NULL, out)) goto done;
    size_t size = 0;
    expect(api.GetFMUState(c, &state), fmi3OK, "fmi3GetFMUState");
    expect(api.SerializedFMUStateSize(c, state, &size), fmi3OK, "fmi3SerializedFMUStateSize");
    bytes = malloc(size ? size : 1);
    if (!bytes) {
        fail("out of memory");
        goto done;
    }
    expect(api.SerializeFMUState(c, state, bytes, size), fmi3OK, "fmi3SerializeFMUState");
    if (failures) goto done;
    if (run_steps(&api, c, state_at, STATE_STEPS, h, &r, row, straight, NULL)) goto done;

    expect(api.SetFMUState(c, state), fmi3OK, "fmi3SetFMUState");
    if (run_steps(&api, c, state_at, STATE_STEPS, h, &r, row, replay, NULL)) goto done;
    if (!same_bits(straight, replay, STATE_STEPS * n))
        fail("the steps after fmi3SetFMUState differ from the first run");

    expect(api.DeserializeFMUState(c, bytes, size, &restored), fmi3OK,
           "fmi3DeserializeFMUState");
    expect(api.SetFMUState(c, restored), fmi3OK, "fmi3SetFMUState (deserialized)");
    if (failures) goto done;
    if (run_steps(&api, c, state_at, STATE_STEPS, h, &r, row, replay, out)) goto done;
    if (!same_bits(straight, replay, STATE_STEPS * n))
        fail("the steps after fmi3DeserializeFMUState differ from the first run");
    if (run_steps(&api, c, state_at + STATE_STEPS, steps - state_at - STATE_STEPS, h, &r, row,
                  NULL, out))
        goto done;

    expect(api.Terminate(c), fmi3OK, "fmi3Terminate");
    double last[MAX_VALUES], after[MAX_VALUES];
    if (r.n_out) expect(api.GetFloat64(c, r.outputs, r.n_out, last, r.n_out), fmi3OK, "fmi3GetFloat64");
    int errors_before = logged_errors;
    fmi3Boolean event, terminate, early;
    double last_time;
    expect(api.DoStep(c, (double)steps * h, h, true, &event, &terminate, &early, &last_time),
           fmi3Error, "fmi3DoStep after fmi3Terminate (wrong state)");
    if (logged_errors == errors_before)
        fail("the refused fmi3DoStep logged no reason with status fmi3Error in logStatusError");
    if (r.n_out) {
        expect(api.GetFloat64(c, r.outputs, r.n_out, after, r.n_out), fmi3OK,
               "fmi3GetFloat64 after the refused call");
        if (!same_bits(last, after, r.n_out)) fail("the refused fmi3DoStep changed the outputs");
    }
    /* Usable again after a reset: the same first step, bit for bit. */
    expect(api.Reset(c), fmi3OK, "fmi3Reset");
    if (initialize(&api, c, int_vrs, int_values, n_int)) goto done;
    if (run_steps(&api, c, 0, 1, h, &r, row, replay, NULL)) goto done;
    if (!same_bits(first, replay, n)) fail("the first step after fmi3Reset differs from the first run");

done:
    if (restored) expect(api.FreeFMUState(c, &restored), fmi3OK, "fmi3FreeFMUState");
    if (state) expect(api.FreeFMUState(c, &state), fmi3OK, "fmi3FreeFMUState");
    if (restored || state) fail("fmi3FreeFMUState did not write NULL back");
    api.FreeInstance(c);
    free(bytes);
    free(row);
    free(first);
    free(straight);
    free(replay);
    if (fclose(out)) fail("writing %s", out_path);
    library_close(lib);
    if (failures) {
        fprintf(stderr, "fmu_host3: %d check(s) failed for %s\n", failures, binary);
        return 1;
    }
    printf("fmu_host3: OK %s: %ld steps of %g s, %zu scalars, %zu arrays of %zu, state restored "
           "and deserialized bit-identically, wrong-state call refused, reset reproduces the "
           "first step\n",
           binary, steps, h, r.n_out, r.n_arrays, r.length);
    return 0;
}
