/*
 * test_fmu.c - the project's own FMI 2.0 importer, driving the FMUs `make fmu` builds
 * (build/libdose-hydraulic.fmu, build/libdose-cam.fmu) as a co-simulation master does: unzip,
 * read modelDescription.xml, dlopen the binary, and run the standard's calling sequences, the
 * replay of saved FMU states, an external controller in the loop, and the calls out of order or
 * with bad arguments that must come back as fmi2Error. The descriptions are checked against the
 * standard's XML schema (xmllint; the schemas are looked for in $FMI_SCHEMA_DIR, else in
 * ../shared/fmi from the directory the tests run in, the project's root) and for what the schema
 * cannot check. The figures are compared with dose_run_cycle's, which `dosesim run` prints.
 */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../fmu/fmi2_api.h"
#include "dose.h"
#include "fmi_description.h"
#include "model_fixtures.h"
#include "test_util.h"

static char fmu_directory[512]; /* where the FMUs are: the build directory, ../ from this program */

typedef struct api {
    fmi2Component (*Instantiate)(fmi2String, fmi2Type, fmi2String, fmi2String, const fmi2CallbackFunctions *,
                                 fmi2Boolean, fmi2Boolean);
    void (*FreeInstance)(fmi2Component);
    fmi2Status (*SetDebugLogging)(fmi2Component, fmi2Boolean, size_t, const fmi2String[]);
    fmi2Status (*SetupExperiment)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real);
    fmi2Status (*EnterInitializationMode)(fmi2Component);
    fmi2Status (*ExitInitializationMode)(fmi2Component);
    fmi2Status (*Terminate)(fmi2Component);
    fmi2Status (*Reset)(fmi2Component);
    fmi2Status (*GetReal)(fmi2Component, const fmi2ValueReference[], size_t, fmi2Real[]);
    fmi2Status (*GetInteger)(fmi2Component, const fmi2ValueReference[], size_t, fmi2Integer[]);
    fmi2Status (*GetBoolean)(fmi2Component, const fmi2ValueReference[], size_t, fmi2Boolean[]);
    fmi2Status (*SetReal)(fmi2Component, const fmi2ValueReference[], size_t, const fmi2Real[]);
    fmi2Status (*SetInteger)(fmi2Component, const fmi2ValueReference[], size_t, const fmi2Integer[]);
    fmi2Status (*GetFMUstate)(fmi2Component, fmi2FMUstate *);
    fmi2Status (*SetFMUstate)(fmi2Component, fmi2FMUstate);
    fmi2Status (*FreeFMUstate)(fmi2Component, fmi2FMUstate *);
    fmi2Status (*SerializedFMUstateSize)(fmi2Component, fmi2FMUstate, size_t *);
    fmi2Status (*SerializeFMUstate)(fmi2Component, fmi2FMUstate, fmi2Byte[], size_t);
    fmi2Status (*DeSerializeFMUstate)(fmi2Component, const fmi2Byte[], size_t, fmi2FMUstate *);
    fmi2Status (*DoStep)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
    fmi2Status (*GetRealStatus)(fmi2Component, const fmi2StatusKind, fmi2Real *);
    fmi2Status (*GetStatus)(fmi2Component, const fmi2StatusKind, fmi2Status *);
    fmi2Status (*CancelStep)(fmi2Component);
    const char *(*GetVersion)(void);
    const char *(*GetTypesPlatform)(void);
} api_t;

typedef struct log_record {
    int count;
    fmi2Status status;
    char category[64], message[2048];
} log_record_t;

typedef struct fmu {
    int drive;
    char unpacked[256], archive[600], binary[600], description_path[600];
    md_description_t md;
    void *so;
    api_t f;
    log_record_t log;
    fmi2CallbackFunctions callbacks;
} fmu_t;

/* One FMU per drive of the library (make fmu lists them through dose_drive_count): by drive,
 * unpacked once for all tests. */
enum { MAX_DRIVES = 16 };
static fmu_t fmus[MAX_DRIVES];
static int ndrives;

static const char *drive_name(int drive)
{
    dose_drive_info_t info = {.size = sizeof info};
    assert_int_equal(dose_drive_info(drive, &info), DOSE_OK);
    return info.name;
}

/* FMI's logger takes a printf format in message: said so, the compiler checks the calls */
static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status, fmi2String category,
                   fmi2String message, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;
static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status, fmi2String category,
                   fmi2String message, ...)
{
    (void)instance;
    log_record_t *r = env;
    va_list ap;
    va_start(ap, message);
    vsnprintf(r->message, sizeof r->message, message, ap);
    va_end(ap);
    snprintf(r->category, sizeof r->category, "%s", category ? category : "");
    r->status = status;
    r->count++;
}

/* The standard's own pattern for a function pointer from dlsym (a data pointer, by POSIX). */
#define LOAD(u, name) (*(void **)(&(u)->f.name) = dlsym((u)->so, "fmi2" #name), assert_non_null((u)->f.name))

static int unpack(fmu_t *u, int drive)
{
    u->drive = drive;
    const char *name = drive_name(drive);
    snprintf(u->archive, sizeof u->archive, "%s/libdose-%s.fmu", fmu_directory, name);
    snprintf(u->unpacked, sizeof u->unpacked, "/tmp/test_fmu_XXXXXX");
    if (mkdtemp(u->unpacked) == NULL) return -1;
    char command[1400];
    snprintf(command, sizeof command, "unzip -q -o '%s' -d '%s'", u->archive, u->unpacked);
    if (system(command) != 0) {
        fprintf(stderr, "test_fmu: cannot unzip %s (make fmu builds it; unzip must be installed)\n", u->archive);
        return -1;
    }
    snprintf(u->description_path, sizeof u->description_path, "%s/modelDescription.xml", u->unpacked);
    char err[300];
    if (md_read(u->description_path, &u->md, err, sizeof err) != 0) {
        fprintf(stderr, "test_fmu: %s\n", err);
        return -1;
    }
    snprintf(u->binary, sizeof u->binary, "%s/binaries/linux64/%s.so", u->unpacked, u->md.model_identifier);
    u->so = dlopen(u->binary, RTLD_NOW | RTLD_LOCAL);
    if (u->so == NULL) {
        fprintf(stderr, "test_fmu: dlopen: %s\n", dlerror());
        return -1;
    }
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, &u->log};
    memcpy(&u->callbacks, &cb, sizeof cb);
    return 0;
}

static int setup(void **state)
{
    (void)state;
    ndrives = dose_drive_count();
    if (ndrives < 2 || ndrives > MAX_DRIVES) return fprintf(stderr, "test_fmu: %d drives\n", ndrives), -1;
    for (int d = 0; d < ndrives; d++) {
        if (unpack(&fmus[d], d) != 0) return -1;
        fmu_t *u = &fmus[d];
        LOAD(u, Instantiate); LOAD(u, FreeInstance); LOAD(u, SetDebugLogging); LOAD(u, SetupExperiment);
        LOAD(u, EnterInitializationMode); LOAD(u, ExitInitializationMode); LOAD(u, Terminate); LOAD(u, Reset);
        LOAD(u, GetReal); LOAD(u, GetInteger); LOAD(u, GetBoolean); LOAD(u, SetReal); LOAD(u, SetInteger);
        LOAD(u, GetFMUstate); LOAD(u, SetFMUstate); LOAD(u, FreeFMUstate); LOAD(u, SerializedFMUstateSize);
        LOAD(u, SerializeFMUstate); LOAD(u, DeSerializeFMUstate); LOAD(u, DoStep); LOAD(u, GetRealStatus);
        LOAD(u, GetStatus); LOAD(u, CancelStep); LOAD(u, GetVersion); LOAD(u, GetTypesPlatform);
    }
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    for (int d = 0; d < ndrives; d++) {
        if (fmus[d].so) dlclose(fmus[d].so);
        if (fmus[d].unpacked[0] != '\0' && strncmp(fmus[d].unpacked, "/tmp/test_fmu_", 14) == 0) {
            char command[400];
            snprintf(command, sizeof command, "rm -rf '%s'", fmus[d].unpacked);
            if (system(command) != 0) fprintf(stderr, "test_fmu: could not remove %s\n", fmus[d].unpacked);
        }
    }
    return 0;
}

/* ---- helpers of a master -------------------------------------------------------------------- */

static unsigned vr_of(const fmu_t *u, const char *name)
{
    const md_variable_t *v = md_find(&u->md, name);
    if (v == NULL) fail_msg("%s has no variable %s", u->md.model_identifier, name);
    return v->vr;
}

static double get_real(const fmu_t *u, fmi2Component c, const char *name)
{
    unsigned vr = vr_of(u, name);
    double x = (double)NAN;
    assert_int_equal(u->f.GetReal(c, &vr, 1, &x), fmi2OK);
    return x;
}

static int get_integer(const fmu_t *u, fmi2Component c, const char *name)
{
    unsigned vr = vr_of(u, name);
    int x = -1;
    assert_int_equal(u->f.GetInteger(c, &vr, 1, &x), fmi2OK);
    return x;
}

static fmi2Status set_real(const fmu_t *u, fmi2Component c, const char *name, double x)
{
    unsigned vr = vr_of(u, name);
    return u->f.SetReal(c, &vr, 1, &x);
}

static fmi2Status set_integer(const fmu_t *u, fmi2Component c, const char *name, int x)
{
    unsigned vr = vr_of(u, name);
    return u->f.SetInteger(c, &vr, 1, &x);
}

static fmi2Component instantiate(fmu_t *u, const char *name)
{
    fmi2Component c = u->f.Instantiate(name, fmi2CoSimulation, u->md.guid, "file:///nonexistent/resources",
                                       &u->callbacks, fmi2False, fmi2False);
    assert_non_null(c);
    return c;
}

/* Instantiated -> step mode, with the experiment starting at 0 and the inputs at their starts. */
static fmi2Component initialized(fmu_t *u, const char *name)
{
    fmi2Component c = instantiate(u, name);
    assert_int_equal(u->f.SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0), fmi2OK);
    assert_int_equal(u->f.EnterInitializationMode(c), fmi2OK);
    for (int k = 0; k < u->md.nvariables; k++) {
        const md_variable_t *v = &u->md.variables[k];
        if (strcmp(v->causality, "input") == 0) assert_int_equal(u->f.SetReal(c, &v->vr, 1, &v->start), fmi2OK);
    }
    assert_int_equal(u->f.ExitInitializationMode(c), fmi2OK);
    return c;
}

/* Every output's value, Reals and Integers, into out (as doubles); returns how many. */
static int outputs(const fmu_t *u, fmi2Component c, double *out)
{
    int n = 0;
    for (int k = 0; k < u->md.nvariables; k++) {
        const md_variable_t *v = &u->md.variables[k];
        if (strcmp(v->causality, "output") != 0) continue;
        if (strcmp(v->type, "Real") == 0) {
            assert_int_equal(u->f.GetReal(c, &v->vr, 1, &out[n]), fmi2OK);
        } else {
            int i;
            assert_int_equal(u->f.GetInteger(c, &v->vr, 1, &i), fmi2OK);
            out[n] = i;
        }
        n++;
    }
    return n;
}

#define STEP 1e-3

/* steps communication steps of STEP from t, every output after each into trace (may be NULL) */
static double run_steps(const fmu_t *u, fmi2Component c, double t, int steps, double *trace, int width)
{
    for (int k = 0; k < steps; k++) {
        assert_int_equal(u->f.DoStep(c, t, STEP, fmi2True), fmi2OK);
        t += STEP;
        if (trace) assert_int_equal(outputs(u, c, trace + (size_t)k * (size_t)width), width);
    }
    return t;
}

static int output_count(const fmu_t *u)
{
    int n = 0;
    for (int k = 0; k < u->md.nvariables; k++) n += strcmp(u->md.variables[k].causality, "output") == 0;
    return n;
}

/* ---- the description ------------------------------------------------------------------------ */

static void test_description_validates_against_the_schema(void **state)
{
    (void)state;
    const char *dir = getenv("FMI_SCHEMA_DIR") ? getenv("FMI_SCHEMA_DIR") : "../shared/fmi";
    char schema[600];
    snprintf(schema, sizeof schema, "%s/fmi2/fmi2ModelDescription.xsd", dir);
    if (access(schema, R_OK) != 0) {
        printf("test_fmu: SKIPPED the schema check: no %s (set FMI_SCHEMA_DIR to the directory with fmi2/ and fmi3/)\n",
               schema);
        skip();
    }
    for (int d = 0; d < ndrives; d++) {
        char command[1400];
        snprintf(command, sizeof command, "xmllint --noout --schema '%s' '%s'", schema, fmus[d].description_path);
        assert_int_equal(system(command), 0);
    }
}

static int unit_index(const md_description_t *md, const char *name)
{
    for (int k = 0; k < md->nunits; k++)
        if (strcmp(md->units[k], name) == 0) return k;
    return -1;
}

static int type_index(const md_description_t *md, const char *name)
{
    for (int k = 0; k < md->ntypes; k++)
        if (strcmp(md->types[k], name) == 0) return k;
    return -1;
}

/* What the schema leaves open: unique value references, the causality/variability/initial
 * combinations FMI 2.0 allows (its section 2.2.7), starts within bounds, units and types
 * declared, ModelStructure indices on the outputs. */
static void test_description_is_consistent(void **state)
{
    (void)state;
    for (int d = 0; d < ndrives; d++) {
        const md_description_t *md = &fmus[d].md;
        assert_string_equal(md->fmi_version, "2.0");
        assert_true(md->can_handle_variable_step && md->can_get_and_set_state && md->can_serialize_state);
        assert_true(md->step_size > 0.0 && md->stop_time > 0.0 && md->nsources > 10);
        for (int k = 0; k < md->nvariables; k++) {
            const md_variable_t *v = &md->variables[k];
            int integral = strcmp(v->type, "Real") != 0;
            for (int j = 0; j < k; j++) {
                int other_integral = strcmp(md->variables[j].type, "Real") != 0;
                if (integral == other_integral && md->variables[j].vr == v->vr)
                    fail_msg("%s and %s share value reference %u", md->variables[j].name, v->name, v->vr);
            }
            if (strcmp(v->causality, "parameter") == 0) {
                assert_true(strcmp(v->variability, "fixed") == 0 || strcmp(v->variability, "tunable") == 0);
                assert_string_equal(v->initial, "exact");
                assert_true(v->has_start);
            } else if (strcmp(v->causality, "input") == 0) {
                assert_true(strcmp(v->variability, "continuous") == 0 || strcmp(v->variability, "discrete") == 0);
                assert_string_equal(v->initial, "");
                assert_true(v->has_start);
            } else if (strcmp(v->causality, "independent") == 0) {
                assert_string_equal(v->name, "time");
                assert_string_equal(v->variability, "continuous");
                assert_false(v->has_start);
                assert_string_equal(v->initial, "");
            } else {
                assert_string_equal(v->causality, "output");
                assert_true(strcmp(v->variability, "continuous") == 0 || strcmp(v->variability, "discrete") == 0);
                if (v->initial[0] == '\0' || strcmp(v->initial, "calculated") == 0) assert_false(v->has_start);
            }
            if (integral && strcmp(v->variability, "continuous") == 0)
                fail_msg("%s: an %s cannot be continuous", v->name, v->type);
            if (v->has_start && v->has_min && !(v->start >= v->min)) fail_msg("%s: start below min", v->name);
            if (v->has_start && v->has_max && !(v->start <= v->max)) fail_msg("%s: start above max", v->name);
            if (v->unit[0] != '\0' && unit_index(md, v->unit) < 0) fail_msg("%s: unit %s not declared", v->name, v->unit);
            if (strcmp(v->type, "Enumeration") == 0) {
                int t = type_index(md, v->declared_type);
                if (t < 0) fail_msg("%s: type %s not declared", v->name, v->declared_type);
                if (v->has_start) assert_true(v->start >= 0 && v->start < md->type_items[t]);
            }
        }
        /* the valve conductances' unit has exponents of one half: declared by name only */
        int half = unit_index(md, "m4/(s.N0.5)");
        assert_true(half >= 0);
        assert_false(md->unit_has_base[half]);
        for (int k = 0; k < md->nunits; k++)
            if (k != half) assert_true(md->unit_has_base[k]);
        /* every output once in Outputs and in InitialUnknowns, ascending, and nothing else */
        int expected = 0;
        for (int k = 0; k < md->nvariables; k++) expected += strcmp(md->variables[k].causality, "output") == 0;
        assert_int_equal(md->noutputs, expected);
        assert_int_equal(md->ninitial_unknowns, expected);
        for (int k = 0; k < md->noutputs; k++) {
            assert_true(md->outputs[k] >= 1 && md->outputs[k] <= md->nvariables);
            assert_string_equal(md->variables[md->outputs[k] - 1].causality, "output");
            assert_true(md->output_dependencies_empty[k]);
            assert_int_equal(md->initial_unknowns[k], md->outputs[k]);
            if (k > 0) assert_true(md->outputs[k] > md->outputs[k - 1]);
        }
    }
}

/* The parameters are the library's table for the drive: every one, with its default and unit. */
static void test_parameters_are_the_library_table(void **state)
{
    (void)state;
    for (int d = 0; d < ndrives; d++) {
        const md_description_t *md = &fmus[d].md;
        int mask = 1 << d, used = 0; /* DOSE_USED_BY_* (dose.h) */
        for (int i = 0; i < dose_param_count(); i++) {
            dose_param_info_t info = {.size = sizeof info};
            assert_int_equal(dose_param_info(i, &info), DOSE_OK);
            const md_variable_t *v = md_find(md, info.name);
            if (!(info.drives & mask)) {
                assert_null(v);
                continue;
            }
            used++;
            if (v == NULL) fail_msg("%s: no variable %s", md->model_identifier, info.name);
            assert_true(v->has_start);
            double start = (double)NAN;
            assert_int_equal(dose_param_default(i, d, &start), DOSE_OK);
            assert_true(v->start == start);
            if ((info.flags & DOSE_PARAM_KIND_MASK) == DOSE_PARAM_REAL && info.unit[0] != '\0')
                assert_true(v->unit[0] != '\0');
        }
        int parameters = 0;
        for (int k = 0; k < md->nvariables; k++) {
            const md_variable_t *v = &md->variables[k];
            parameters += strcmp(v->causality, "parameter") == 0 || strcmp(v->name, "line.delivery_pressure") == 0;
        }
        assert_int_equal(parameters, used + 1); /* and the FMU's own: controller */
        assert_string_equal(md_find(md, "line.delivery_pressure")->causality, "input");
        assert_string_equal(md_find(md, "u")->causality, "input");
        assert_string_equal(md_find(md, "dispenser.bore")->variability, "fixed");
        assert_string_equal(md_find(md, "line.supply_pressure")->variability, "tunable");
    }
}

/* A drive's FMU has the outputs of what the drive has (dose_drive_info_t.reports), no others:
 * the shaft's angle, the power chamber's pressure, the cam's pressure angle. */
static void test_outputs_follow_what_the_drive_reports(void **state)
{
    (void)state;
    static const struct {
        const char *name;
        int requires;
    } outputs[] = {
        {"phi", DOSE_REPORTS_SHAFT},         {"motor_torque", DOSE_REPORTS_SHAFT},
        {"cycle.e_motor", DOSE_REPORTS_SHAFT}, {"p_pow", DOSE_REPORTS_POWER_CHAMBER},
        {"q_unload", DOSE_REPORTS_POWER_CHAMBER}, {"last_cycle.p_pow_max", DOSE_REPORTS_POWER_CHAMBER},
        {"pressure_angle", DOSE_REPORTS_CAM}, {"cycle.pressure_angle_max", DOSE_REPORTS_CAM},
        {"x", 0}, {"p_disp", 0}, {"v_out", 0}, {"cycle.v_delivered", 0},
    };
    for (int d = 0; d < ndrives; d++) {
        dose_drive_info_t info = {.size = sizeof info};
        assert_int_equal(dose_drive_info(d, &info), DOSE_OK);
        for (size_t k = 0; k < sizeof outputs / sizeof outputs[0]; k++) {
            const md_variable_t *v = md_find(&fmus[d].md, outputs[k].name);
            int expected = (outputs[k].requires & ~info.reports) == 0;
            if ((v != NULL) != expected)
                fail_msg("%s FMU: %s is %s", info.name, outputs[k].name, v ? "there" : "missing");
            if (v != NULL) assert_string_equal(v->causality, "output");
        }
    }
}

/* The binary exports the FMI 2.0 co-simulation functions and nothing else. */
static void test_binary_exports_exactly_the_fmi2_functions(void **state)
{
    (void)state;
    static const char *const expected[] = {
        "fmi2CancelStep", "fmi2DeSerializeFMUstate", "fmi2DoStep", "fmi2EnterInitializationMode",
        "fmi2ExitInitializationMode", "fmi2FreeFMUstate", "fmi2FreeInstance", "fmi2GetBoolean",
        "fmi2GetBooleanStatus", "fmi2GetDirectionalDerivative", "fmi2GetFMUstate", "fmi2GetInteger",
        "fmi2GetIntegerStatus", "fmi2GetReal", "fmi2GetRealOutputDerivatives", "fmi2GetRealStatus", "fmi2GetStatus",
        "fmi2GetString", "fmi2GetStringStatus", "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2Instantiate",
        "fmi2Reset", "fmi2SerializeFMUstate", "fmi2SerializedFMUstateSize", "fmi2SetBoolean", "fmi2SetDebugLogging",
        "fmi2SetFMUstate", "fmi2SetInteger", "fmi2SetReal", "fmi2SetRealInputDerivatives", "fmi2SetString",
        "fmi2SetupExperiment", "fmi2Terminate"};
    for (int d = 0; d < ndrives; d++) {
        char command[800], line[256];
        snprintf(command, sizeof command, "nm -D --defined-only '%s' | awk '$2 ~ /^[TDBRVW]$/ {print $3}' | LC_ALL=C sort",
                 fmus[d].binary);
        FILE *p = popen(command, "r");
        assert_non_null(p);
        size_t n = 0;
        while (fgets(line, sizeof line, p) != NULL) {
            line[strcspn(line, "\n")] = '\0';
            if (n >= sizeof expected / sizeof expected[0]) fail_msg("exports %s beyond the fmi2 functions", line);
            if (strcmp(line, expected[n]) != 0) fail_msg("export %zu: %s, expected %s", n, line, expected[n]);
            n++;
        }
        assert_int_equal(pclose(p), 0);
        assert_int_equal(n, sizeof expected / sizeof expected[0]);
        assert_string_equal(fmus[d].f.GetVersion(), "2.0");
        assert_string_equal(fmus[d].f.GetTypesPlatform(), "default");
    }
}

/* ---- the standard's sequences --------------------------------------------------------------- */

/* Instantiate, initialize, 2 s at 1 ms, read the outputs, terminate, free: the first cycle's
 * figures are dose_run_cycle's (dosesim run's), to the tolerance of an integrator restarted at
 * every communication point. */
static void test_two_seconds_at_one_millisecond_give_the_cycle_figures(void **state)
{
    (void)state;
    for (int d = 0; d < ndrives; d++) {
        fmu_t *u = &fmus[d];
        dose_model_t *m = dose_model_new(d);
        dose_cycle_t expected = new_cycle();
        assert_int_equal(dose_run_cycle(m, &expected), DOSE_OK);
        fmi2Component c = initialized(u, "sequence");
        double t = 0.0, delivered_by_cycles = 0.0;
        int first_cycle_seen = 0, cycles_seen = 0;
        for (int k = 0; k < 2000; k++) {
            assert_int_equal(u->f.DoStep(c, t, STEP, fmi2True), fmi2OK);
            t += STEP;
            int cycles = get_integer(u, c, "cycles");
            assert_true(cycles == cycles_seen || cycles == cycles_seen + 1); /* a cycle is longer than a step */
            if (cycles > cycles_seen) delivered_by_cycles += get_real(u, c, "last_cycle.v_delivered");
            cycles_seen = cycles;
            if (!first_cycle_seen && cycles == 1) {
                first_cycle_seen = 1;
                assert_close(get_real(u, c, "last_cycle.duration"), expected.duration, 1e-5);
                assert_close(get_real(u, c, "last_cycle.v_delivered"), expected.v_delivered, 1e-5);
                assert_close(get_real(u, c, "last_cycle.v_intake"), expected.v_intake, 1e-5);
                assert_close(get_real(u, c, "last_cycle.p_disp_max"), expected.p_disp_max, 1e-4);
                assert_close(get_real(u, c, "last_cycle.e_motor"), expected.e_motor, 1e-4);
                assert_close(get_real(u, c, "last_cycle.forward_duration"), expected.forward_duration, 1e-5);
                assert_int_equal(get_integer(u, c, "last_cycle.flags"), expected.flags & ~DOSE_FLAG_STIFF);
            }
        }
        assert_true(first_cycle_seen);
        double reached = 0.0;
        assert_int_equal(u->f.GetRealStatus(c, fmi2LastSuccessfulTime, &reached), fmi2OK);
        assert_close(reached, 2.0, 1e-12);
        assert_close(get_real(u, c, "time"), 2.0, 1e-12);
        /* the totals agree with the cycles: V_out is what the ended cycles and the one under way delivered */
        double v_out = get_real(u, c, "v_out");
        assert_close(v_out, delivered_by_cycles + get_real(u, c, "cycle.v_delivered"), 1e-12);
        assert_close(get_real(u, c, "cycle.duration"), 2.0 - get_real(u, c, "cycle.t_start"), 1e-9);
        assert_int_equal(u->f.Terminate(c), fmi2OK);
        assert_true(get_real(u, c, "v_out") == v_out); /* the values stay readable when terminated */
        u->f.FreeInstance(c);
        dose_model_free(m);
    }
}

/* Get, set and serialize an FMU state mid-cycle: the run from it repeats bit for bit, in the same
 * instance and in another; fmi2Reset starts over as a new instance. */
static void test_states_replay_bit_for_bit_and_reset_starts_over(void **state)
{
    (void)state;
    enum { STEPS = 900 };
    for (int d = 0; d < ndrives; d++) {
        fmu_t *u = &fmus[d];
        int width = output_count(u);
        double *a = malloc(sizeof(double) * STEPS * (size_t)width), *b = malloc(sizeof(double) * STEPS * (size_t)width);
        assert_non_null(a);
        assert_non_null(b);
        fmi2Component c = initialized(u, "replay");
        double t0 = run_steps(u, c, 0.0, 700, NULL, width);
        fmi2FMUstate saved = NULL, restored = NULL, other_state = NULL;
        assert_int_equal(u->f.GetFMUstate(c, &saved), fmi2OK);
        size_t size = 0;
        assert_int_equal(u->f.SerializedFMUstateSize(c, saved, &size), fmi2OK);
        fmi2Byte *bytes = malloc(size);
        assert_non_null(bytes);
        assert_int_equal(u->f.SerializeFMUstate(c, saved, bytes, size), fmi2OK);

        double at_save[MD_MAX_VARIABLES], at_restore[MD_MAX_VARIABLES];
        assert_int_equal(outputs(u, c, at_save), width);
        run_steps(u, c, t0, STEPS, a, width);
        assert_int_equal(u->f.SetFMUstate(c, saved), fmi2OK);
        assert_int_equal(outputs(u, c, at_restore), width);
        assert_memory_equal(at_save, at_restore, sizeof(double) * (size_t)width); /* the outputs as saved */
        run_steps(u, c, t0, STEPS, b, width);
        assert_memory_equal(a, b, sizeof(double) * STEPS * (size_t)width);

        memset(b, 0, sizeof(double) * STEPS * (size_t)width);
        assert_int_equal(u->f.DeSerializeFMUstate(c, bytes, size, &restored), fmi2OK);
        assert_int_equal(u->f.SetFMUstate(c, restored), fmi2OK);
        run_steps(u, c, t0, STEPS, b, width);
        assert_memory_equal(a, b, sizeof(double) * STEPS * (size_t)width);

        fmi2Component other = instantiate(u, "other");
        memset(b, 0, sizeof(double) * STEPS * (size_t)width);
        assert_int_equal(u->f.DeSerializeFMUstate(other, bytes, size, &other_state), fmi2OK);
        assert_int_equal(u->f.SetFMUstate(other, other_state), fmi2OK);
        run_steps(u, other, t0, STEPS, b, width);
        assert_memory_equal(a, b, sizeof(double) * STEPS * (size_t)width);

        /* fmi2Reset: instantiated again, the parameters at their defaults */
        assert_int_equal(set_real(u, other, "line.supply_pressure", 2e5), fmi2OK);
        assert_int_equal(u->f.Reset(other), fmi2OK);
        assert_int_equal(u->f.DoStep(other, 0.0, STEP, fmi2True), fmi2Error); /* not initialized */
        assert_int_equal(u->f.Reset(other), fmi2OK);
        assert_int_equal(u->f.EnterInitializationMode(other), fmi2OK);
        assert_int_equal(u->f.ExitInitializationMode(other), fmi2OK);
        assert_close(get_real(u, other, "line.supply_pressure"), md_find(&u->md, "line.supply_pressure")->start, 0.0);
        fmi2Component fresh = initialized(u, "fresh");
        run_steps(u, other, 0.0, 50, a, width);
        run_steps(u, fresh, 0.0, 50, b, width);
        assert_memory_equal(a, b, sizeof(double) * 50 * (size_t)width);

        assert_int_equal(u->f.FreeFMUstate(c, &saved), fmi2OK);
        assert_null(saved);
        assert_int_equal(u->f.FreeFMUstate(c, &restored), fmi2OK);
        assert_int_equal(u->f.FreeFMUstate(other, &other_state), fmi2OK);
        u->f.FreeInstance(c);
        u->f.FreeInstance(other);
        u->f.FreeInstance(fresh);
        free(bytes);
        free(a);
        free(b);
    }
}

/* Under an external controller (u held by the master, dose_step carrying the integration on from
 * one communication step to the next) an FMU state holds the integrator's continuation too: the
 * run from it repeats bit for bit, after a change of u as well, in the same instance and in
 * another one that had run elsewhere. */
static void test_states_replay_bit_for_bit_under_an_external_controller(void **state)
{
    (void)state;
    enum { BEFORE = 300, STEPS = 500 };
    for (int d = 0; d < ndrives; d++) {
        fmu_t *u = &fmus[d];
        int width = output_count(u);
        double *a = malloc(sizeof(double) * STEPS * (size_t)width), *b = malloc(sizeof(double) * STEPS * (size_t)width);
        assert_non_null(a);
        assert_non_null(b);
        fmi2Component c[2];
        for (int k = 0; k < 2; k++) {
            c[k] = instantiate(u, k == 0 ? "external" : "elsewhere");
            assert_int_equal(set_integer(u, c[k], "controller", 1), fmi2OK);
            assert_int_equal(u->f.SetupExperiment(c[k], fmi2False, 0.0, 0.0, fmi2False, 0.0), fmi2OK);
            assert_int_equal(u->f.EnterInitializationMode(c[k]), fmi2OK);
            assert_int_equal(u->f.ExitInitializationMode(c[k]), fmi2OK);
            assert_int_equal(set_real(u, c[k], "u", 1.0), fmi2OK);
        }
        double t0 = run_steps(u, c[0], 0.0, BEFORE, NULL, width);
        run_steps(u, c[1], 0.0, 123, NULL, width); /* the other instance somewhere else */
        fmi2FMUstate saved = NULL, other_state = NULL;
        assert_int_equal(u->f.GetFMUstate(c[0], &saved), fmi2OK);
        size_t size = 0;
        assert_int_equal(u->f.SerializedFMUstateSize(c[0], saved, &size), fmi2OK);
        fmi2Byte *bytes = malloc(size);
        assert_non_null(bytes);
        assert_int_equal(u->f.SerializeFMUstate(c[0], saved, bytes, size), fmi2OK);

        double *trace[2] = {a, b};
        for (int pass = 0; pass < 3; pass++) {
            fmi2Component on = pass == 2 ? c[1] : c[0];
            if (pass == 1) assert_int_equal(u->f.SetFMUstate(c[0], saved), fmi2OK);
            if (pass == 2) {
                assert_int_equal(u->f.DeSerializeFMUstate(c[1], bytes, size, &other_state), fmi2OK);
                assert_int_equal(u->f.SetFMUstate(c[1], other_state), fmi2OK);
            }
            double *out = trace[pass == 0 ? 0 : 1];
            memset(out, 0, sizeof(double) * STEPS * (size_t)width);
            double t = run_steps(u, on, t0, STEPS / 2, out, width);
            assert_int_equal(set_real(u, on, "u", 0.5), fmi2OK); /* a change of u: a restart there */
            run_steps(u, on, t, STEPS - STEPS / 2, out + (size_t)(STEPS / 2) * (size_t)width, width);
            assert_int_equal(set_real(u, on, "u", 1.0), fmi2OK);
            if (pass > 0) assert_memory_equal(a, b, sizeof(double) * STEPS * (size_t)width);
        }
        assert_int_equal(u->f.FreeFMUstate(c[0], &saved), fmi2OK);
        assert_int_equal(u->f.FreeFMUstate(c[1], &other_state), fmi2OK);
        u->f.FreeInstance(c[0]);
        u->f.FreeInstance(c[1]);
        free(bytes);
        free(a);
        free(b);
    }
}

/* A controller of the master's own through FMI: the limit-switch schedule on the outputs (motor
 * on until the plunger is at the top, off until it is back at the bottom) doses as the built-in
 * controller does, to the delay of one communication step. */
static void test_external_controller_in_the_loop(void **state)
{
    (void)state;
    fmu_t *u = &fmus[DOSE_DRIVE_HYDRAULIC];
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    dose_cycle_t expected = new_cycle();
    assert_int_equal(dose_run_cycle(m, &expected), DOSE_OK);
    dose_model_free(m);

    fmi2Component c = instantiate(u, "controller in the loop");
    assert_int_equal(set_integer(u, c, "controller", 1), fmi2OK);
    assert_int_equal(u->f.SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0), fmi2OK);
    assert_int_equal(u->f.EnterInitializationMode(c), fmi2OK);
    assert_int_equal(u->f.ExitInitializationMode(c), fmi2OK);
    double t = 0.0, command = 1.0;
    int reached_top = 0;
    for (int k = 0; k < 3000; k++) {
        assert_int_equal(set_real(u, c, "u", command), fmi2OK);
        assert_int_equal(u->f.DoStep(c, t, STEP, fmi2True), fmi2OK);
        t += STEP;
        int mode = get_integer(u, c, "mode");
        if (mode == DOSE_MODE_AT_TOP) reached_top = 1, command = 0.0;
        if (reached_top && mode == DOSE_MODE_AT_BOTTOM) break;
    }
    assert_true(reached_top);
    assert_close(t, expected.duration, 2e-3);
    assert_close(get_real(u, c, "v_out"), expected.v_delivered, 1e-4);
    assert_int_equal(get_integer(u, c, "cycles"), 0); /* no built-in cycles under an external controller */
    u->f.FreeInstance(c);
}

/* An importer on another platform builds the FMU from sources/ alone, as docs/fmu.md says: every
 * file of <SourceFiles>, C99, sources/ the one include directory. The binary it makes runs as
 * the shipped one does. */
static void test_sources_build_the_same_fmu(void **state)
{
    (void)state;
    fmu_t *u = &fmus[DOSE_DRIVE_CAM];
    char list[600], so[600], command[2400];
    snprintf(list, sizeof list, "%s/binaries/sources.list", u->unpacked);
    snprintf(so, sizeof so, "%s/binaries/from_sources.so", u->unpacked);
    snprintf(command, sizeof command,
             "cd '%s' && sed -n 's/.*<File name=\"\\([^\"]*\\)\".*/sources\\/\\1/p' modelDescription.xml > '%s' && "
             "%s -std=c99 -O2 -fPIC -shared -I sources -o '%s' $(cat '%s') -lm",
             u->unpacked, list, getenv("CC") ? getenv("CC") : "cc", so, list);
    assert_int_equal(system(command), 0);
    void *built = dlopen(so, RTLD_NOW | RTLD_LOCAL);
    assert_non_null(built);
    fmu_t copy = *u;
    copy.so = built;
    fmu_t *b = &copy;
    LOAD(b, Instantiate); LOAD(b, FreeInstance); LOAD(b, SetupExperiment); LOAD(b, EnterInitializationMode);
    LOAD(b, ExitInitializationMode); LOAD(b, SetReal); LOAD(b, GetReal); LOAD(b, GetInteger); LOAD(b, DoStep);
    int width = output_count(u);
    double a[MD_MAX_VARIABLES], c_out[MD_MAX_VARIABLES];
    fmi2Component shipped = initialized(u, "shipped"), rebuilt = initialized(b, "rebuilt");
    run_steps(u, shipped, 0.0, 300, NULL, width);
    run_steps(b, rebuilt, 0.0, 300, NULL, width);
    assert_int_equal(outputs(u, shipped, a), width);
    assert_int_equal(outputs(b, rebuilt, c_out), width);
    for (int k = 0; k < width; k++) assert_close_at(c_out[k], a[k], 1e-9, 1e-12, "output", __FILE__, __LINE__);
    u->f.FreeInstance(shipped);
    b->f.FreeInstance(rebuilt);
    dlclose(built);
}

/* ---- calls the standard forbids, and bad arguments ------------------------------------------ */

#define ASSERT_REFUSED(u, call, text)                                                     \
    do {                                                                                  \
        int count_before = (u)->log.count;                                                \
        assert_int_equal((call), fmi2Error);                                              \
        assert_true((u)->log.count > count_before);                                       \
        assert_int_equal((u)->log.status, fmi2Error);                                     \
        if (strstr((u)->log.message, (text)) == NULL)                                     \
            fail_msg("logged \"%s\", expected it to say \"%s\"", (u)->log.message, text); \
    } while (0)

static void test_bad_sequences_are_refused(void **state)
{
    (void)state;
    for (int d = 0; d < ndrives; d++) {
        fmu_t *u = &fmus[d];
        unsigned vr = vr_of(u, "p_disp"), unknown = 999999u;
        double x = 0.0, xs[2] = {0.0, 0.0};

        /* no instance, no callbacks, a foreign guid, the wrong interface */
        assert_int_equal(u->f.DoStep(NULL, 0.0, STEP, fmi2True), fmi2Error);
        assert_int_equal(u->f.GetReal(NULL, &vr, 1, &x), fmi2Error);
        u->f.FreeInstance(NULL);
        assert_null(u->f.Instantiate("x", fmi2CoSimulation, u->md.guid, NULL, NULL, fmi2False, fmi2False));
        assert_null(u->f.Instantiate("x", fmi2CoSimulation, "{00000000-0000-0000-0000-000000000000}", NULL,
                                     &u->callbacks, fmi2False, fmi2False));
        assert_non_null(strstr(u->log.message, "is not this FMU's"));
        assert_null(u->f.Instantiate("x", fmi2ModelExchange, u->md.guid, NULL, &u->callbacks, fmi2False, fmi2False));
        assert_null(u->f.Instantiate(NULL, fmi2CoSimulation, u->md.guid, NULL, &u->callbacks, fmi2False, fmi2False));

        fmi2Component c = instantiate(u, "bad");
        /* a step before the initialization, then the error state until fmi2Reset */
        ASSERT_REFUSED(u, u->f.DoStep(c, 0.0, STEP, fmi2True), "not allowed in state instantiated");
        ASSERT_REFUSED(u, u->f.EnterInitializationMode(c), "not allowed in state error");
        assert_int_equal(u->f.Reset(c), fmi2OK);
        ASSERT_REFUSED(u, u->f.GetReal(c, &vr, 1, &x), "not allowed in state instantiated");
        assert_int_equal(u->f.Reset(c), fmi2OK);
        ASSERT_REFUSED(u, u->f.ExitInitializationMode(c), "not allowed in state instantiated");
        assert_int_equal(u->f.Reset(c), fmi2OK);
        ASSERT_REFUSED(u, u->f.Terminate(c), "not allowed");
        assert_int_equal(u->f.Reset(c), fmi2OK);
        /* the model's own message for a bad value, and nothing changed */
        ASSERT_REFUSED(u, set_real(u, c, "dispenser.bore", -1.0), "dispenser.bore = -1: must be in [0.0001, 10]");
        assert_int_equal(u->f.Reset(c), fmi2OK);
        ASSERT_REFUSED(u, set_real(u, c, "u", 2.0), "u = 2: must be in [0, 1]");
        assert_int_equal(u->f.Reset(c), fmi2OK);
        ASSERT_REFUSED(u, set_integer(u, c, "controller", 7), "controller = 7");
        assert_int_equal(u->f.Reset(c), fmi2OK);
        ASSERT_REFUSED(u, set_real(u, c, "p_disp", 1e5), "is an output");
        assert_int_equal(u->f.Reset(c), fmi2OK);
        ASSERT_REFUSED(u, set_real(u, c, "time", 1.0), "is the independent variable");
        assert_int_equal(u->f.Reset(c), fmi2OK);
        ASSERT_REFUSED(u, set_real(u, c, "controller", 1.0), "is an Integer or Enumeration");
        assert_int_equal(u->f.Reset(c), fmi2OK);
        ASSERT_REFUSED(u, u->f.SetDebugLogging(c, fmi2True, 1, (const fmi2String[]){"logNothing"}), "logNothing");
        assert_int_equal(u->f.Reset(c), fmi2OK);
        /* parameters that contradict each other stop the initialization with the model's words */
        if (d == DOSE_DRIVE_CAM) {
            assert_int_equal(set_real(u, c, "cam.rise", 4.0), fmi2OK);
            assert_int_equal(set_real(u, c, "cam.return", 4.0), fmi2OK);
            assert_int_equal(u->f.EnterInitializationMode(c), fmi2OK);
            ASSERT_REFUSED(u, u->f.ExitInitializationMode(c), "cam.rise");
            assert_int_equal(u->f.Reset(c), fmi2OK);
        }

        /* in step mode */
        assert_int_equal(u->f.EnterInitializationMode(c), fmi2OK);
        assert_int_equal(u->f.ExitInitializationMode(c), fmi2OK);
        ASSERT_REFUSED(u, set_real(u, c, "plunger.stroke", 0.03), "plunger.stroke is a fixed parameter");
        assert_int_equal(u->f.Reset(c), fmi2OK);
        assert_int_equal(u->f.EnterInitializationMode(c), fmi2OK);
        assert_int_equal(u->f.ExitInitializationMode(c), fmi2OK);
        ASSERT_REFUSED(u, u->f.GetReal(c, &unknown, 1, &x), "value reference 999999");
        assert_int_equal(u->f.Reset(c), fmi2OK);
        assert_int_equal(u->f.EnterInitializationMode(c), fmi2OK);
        assert_int_equal(u->f.ExitInitializationMode(c), fmi2OK);
        ASSERT_REFUSED(u, u->f.GetReal(c, NULL, 1, xs), "NULL");
        assert_int_equal(u->f.Reset(c), fmi2OK);
        assert_int_equal(u->f.EnterInitializationMode(c), fmi2OK);
        assert_int_equal(u->f.ExitInitializationMode(c), fmi2OK);
        ASSERT_REFUSED(u, u->f.GetReal(c, &vr, 1, NULL), "NULL");
        assert_int_equal(u->f.Reset(c), fmi2OK);
        assert_int_equal(u->f.EnterInitializationMode(c), fmi2OK);
        assert_int_equal(u->f.ExitInitializationMode(c), fmi2OK);
        ASSERT_REFUSED(u, u->f.GetFMUstate(c, NULL), "NULL");
        assert_int_equal(u->f.Reset(c), fmi2OK);
        assert_int_equal(u->f.EnterInitializationMode(c), fmi2OK);
        assert_int_equal(u->f.ExitInitializationMode(c), fmi2OK);
        ASSERT_REFUSED(u, u->f.SetFMUstate(c, NULL), "not an FMU state");
        assert_int_equal(u->f.Reset(c), fmi2OK);
        assert_int_equal(u->f.EnterInitializationMode(c), fmi2OK);
        assert_int_equal(u->f.ExitInitializationMode(c), fmi2OK);
        fmi2Byte garbage[64];
        memset(garbage, 0x5a, sizeof garbage);
        fmi2FMUstate none = NULL;
        ASSERT_REFUSED(u, u->f.DeSerializeFMUstate(c, garbage, sizeof garbage, &none), "not a serialized state");
        assert_null(none);
        assert_int_equal(u->f.Reset(c), fmi2OK);
        assert_int_equal(u->f.EnterInitializationMode(c), fmi2OK);
        assert_int_equal(u->f.ExitInitializationMode(c), fmi2OK);
        ASSERT_REFUSED(u, u->f.DoStep(c, 0.5, STEP, fmi2True), "but the FMU is at t = 0");
        assert_int_equal(u->f.Reset(c), fmi2OK);
        assert_int_equal(u->f.EnterInitializationMode(c), fmi2OK);
        assert_int_equal(u->f.ExitInitializationMode(c), fmi2OK);
        ASSERT_REFUSED(u, u->f.DoStep(c, 0.0, -STEP, fmi2True), "must be finite, the step >= 0");
        assert_int_equal(u->f.Reset(c), fmi2OK);
        assert_int_equal(u->f.EnterInitializationMode(c), fmi2OK);
        assert_int_equal(u->f.ExitInitializationMode(c), fmi2OK);
        ASSERT_REFUSED(u, u->f.CancelStep(c), "not provided");
        assert_int_equal(u->f.Reset(c), fmi2OK);
        assert_int_equal(u->f.EnterInitializationMode(c), fmi2OK);
        assert_int_equal(u->f.ExitInitializationMode(c), fmi2OK);
        /* an experiment that starts at 5 s: the FMU's clock is the master's */
        assert_int_equal(u->f.Reset(c), fmi2OK);
        assert_int_equal(u->f.SetupExperiment(c, fmi2False, 0.0, 5.0, fmi2False, 0.0), fmi2OK);
        assert_int_equal(u->f.EnterInitializationMode(c), fmi2OK);
        assert_int_equal(u->f.ExitInitializationMode(c), fmi2OK);
        assert_close(get_real(u, c, "time"), 5.0, 0.0);
        run_steps(u, c, 5.0, 100, NULL, 0);
        fmi2Component from_zero = initialized(u, "from zero");
        run_steps(u, from_zero, 0.0, 100, NULL, 0);
        assert_close(get_real(u, c, "v_out"), get_real(u, from_zero, "v_out"), 1e-9); /* the model is autonomous */
        assert_close(get_real(u, c, "cycle.t_start"), 5.0, 0.0);
        u->f.FreeInstance(from_zero);
        ASSERT_REFUSED(u, u->f.DoStep(c, 0.0, STEP, fmi2True), "but the FMU is at t = 5.");
        assert_int_equal(u->f.Reset(c), fmi2OK);
        assert_int_equal(u->f.EnterInitializationMode(c), fmi2OK);
        assert_int_equal(u->f.ExitInitializationMode(c), fmi2OK);
        /* a tunable parameter may change between steps; a change its rules refuse is undone */
        assert_int_equal(set_real(u, c, "line.supply_pressure", 2e5), fmi2OK);
        assert_int_equal(u->f.DoStep(c, 0.0, STEP, fmi2True), fmi2OK);
        ASSERT_REFUSED(u, set_real(u, c, "solver.rtol", 5.0), "solver.rtol");
        assert_close(get_real(u, c, "solver.rtol"), md_find(&u->md, "solver.rtol")->start, 0.0);
        assert_int_equal(u->f.Reset(c), fmi2OK);

        /* a step the model cannot finish: fmi2Discard, the time it reached, then terminate */
        assert_int_equal(u->f.EnterInitializationMode(c), fmi2OK);
        assert_int_equal(set_integer(u, c, "solver.max_steps", 3), fmi2OK);
        assert_int_equal(u->f.ExitInitializationMode(c), fmi2OK);
        assert_int_equal(u->f.DoStep(c, 0.0, 0.5, fmi2True), fmi2Discard);
        assert_non_null(strstr(u->log.message, "solver.max_steps = 3 reached"));
        double reached = -1.0;
        fmi2Status step_status = fmi2OK;
        assert_int_equal(u->f.GetRealStatus(c, fmi2LastSuccessfulTime, &reached), fmi2OK);
        assert_true(reached > 0.0 && reached < 0.5);
        assert_int_equal(u->f.GetStatus(c, fmi2DoStepStatus, &step_status), fmi2OK);
        assert_int_equal(step_status, fmi2Discard);
        ASSERT_REFUSED(u, u->f.DoStep(c, reached, STEP, fmi2True), "not allowed in state step failed");
        assert_int_equal(u->f.Reset(c), fmi2OK);
        u->f.FreeInstance(c);
    }
}

int main(int argc, char **argv)
{
    (void)argc;
    /* the FMUs are in the build directory, the parent of this program's */
    snprintf(fmu_directory, sizeof fmu_directory, "%s", argv[0]);
    char *slash = strrchr(fmu_directory, '/');
    if (slash != NULL) *slash = '\0';
    else snprintf(fmu_directory, sizeof fmu_directory, ".");
    strncat(fmu_directory, "/..", sizeof fmu_directory - strlen(fmu_directory) - 1);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_description_validates_against_the_schema),
        cmocka_unit_test(test_description_is_consistent),
        cmocka_unit_test(test_parameters_are_the_library_table),
        cmocka_unit_test(test_outputs_follow_what_the_drive_reports),
        cmocka_unit_test(test_binary_exports_exactly_the_fmi2_functions),
        cmocka_unit_test(test_two_seconds_at_one_millisecond_give_the_cycle_figures),
        cmocka_unit_test(test_states_replay_bit_for_bit_and_reset_starts_over),
        cmocka_unit_test(test_external_controller_in_the_loop),
        cmocka_unit_test(test_states_replay_bit_for_bit_under_an_external_controller),
        cmocka_unit_test(test_sources_build_the_same_fmu),
        cmocka_unit_test(test_bad_sequences_are_refused),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
