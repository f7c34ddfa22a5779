/*
 * model_description.c - writes an FMU's modelDescription.xml for co-simulation, FMI 2.0 or 3.0,
 * or the FMI 3.0 sources/buildDescription.xml, to standard output, from the library's parameter
 * table and the FMU's variables (variables.c):
 *
 *     model_description fmi2|fmi3|build DRIVE [SOURCE_FILE ...]
 *     model_description drives          (the library's drives, one name a line)
 *
 * The source files (paths under the FMU's sources/ directory) are listed in FMI 2.0's
 * <SourceFiles> or in the build description, so that an importer can build the FMU for its own
 * platform. Both versions describe the same variables, value references and units.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dose.h"
#include "instance.h"
#include "units.h"
#include "variables.h"

#define MAX_UNITS 64

/* XML attribute text: the five characters XML reserves, escaped. */
static void put_escaped(FILE *out, const char *text)
{
    for (const char *p = text; *p; p++) {
        switch (*p) {
        case '&': fputs("&amp;", out); break;
        case '<': fputs("&lt;", out); break;
        case '>': fputs("&gt;", out); break;
        case '"': fputs("&quot;", out); break;
        case '\'': fputs("&apos;", out); break;
        default: fputc(*p, out);
        }
    }
}

static void put_attribute(FILE *out, const char *name, const char *value)
{
    fprintf(out, " %s=\"", name);
    put_escaped(out, value);
    fputc('"', out);
}

/* The shortest decimal that reads back to the same double. */
static void put_number(FILE *out, const char *name, double x)
{
    char text[40];
    for (int digits = 6; digits <= 17; digits++) {
        snprintf(text, sizeof text, "%.*g", digits, x);
        if (strtod(text, NULL) == x) break;
    }
    fprintf(out, " %s=\"%s\"", name, text);
}

static const char *causality_name(fmu_causality_t c)
{
    switch (c) {
    case FMU_PARAMETER: return "parameter";
    case FMU_INPUT: return "input";
    case FMU_INDEPENDENT: return "independent";
    default: return "output";
    }
}

static const char *variability_name(fmu_variability_t v)
{
    switch (v) {
    case FMU_FIXED: return "fixed";
    case FMU_TUNABLE: return "tunable";
    case FMU_DISCRETE: return "discrete";
    default: return "continuous";
    }
}

/* The unit texts the variables use, each once, in the order first met. */
static int collect_units(int drive, const char *units[], int max)
{
    int n = 0;
    for (int k = 0; k < fmu_variable_count(drive); k++) {
        fmu_variable_t v;
        fmu_variable_at(drive, k, &v);
        if (v.type != FMU_REAL || v.unit[0] == '\0') continue;
        int seen = 0;
        for (int j = 0; j < n && !seen; j++) seen = strcmp(units[j], v.unit) == 0;
        if (!seen && n < max) units[n++] = v.unit;
    }
    return n;
}

static int put_unit_definitions(FILE *out, int drive)
{
    const char *units[MAX_UNITS];
    int n = collect_units(drive, units, MAX_UNITS);
    fputs("  <UnitDefinitions>\n", out);
    for (int j = 0; j < n; j++) {
        fmu_unit_t u;
        if (fmu_unit_parse(units[j], &u) != 0) {
            fprintf(stderr, "model_description: unit \"%s\": a symbol this generator does not know\n", units[j]);
            return -1;
        }
        fputs("    <Unit", out);
        put_attribute(out, "name", u.name);
        if (!u.whole) { /* a fractional exponent: FMI's BaseUnit cannot state it, the name must do */
            fputs("/>\n", out);
            continue;
        }
        fputs("><BaseUnit", out);
        for (int k = 0; k < UNIT_N_BASE; k++)
            if (u.exponent[k] != 0.0) fprintf(out, " %s=\"%d\"", fmu_unit_base_name(k), (int)u.exponent[k]);
        if (u.factor != 1.0) put_number(out, "factor", u.factor);
        fputs("/></Unit>\n", out);
    }
    fputs("  </UnitDefinitions>\n", out);
    return 0;
}

static void put_type_definitions(FILE *out, int drive, int fmi3)
{
    fputs("  <TypeDefinitions>\n", out);
    const char *done[32];
    int ndone = 0;
    for (int k = 0; k < fmu_variable_count(drive); k++) {
        fmu_variable_t v;
        fmu_variable_at(drive, k, &v);
        if (v.type != FMU_ENUMERATION) continue;
        int seen = 0;
        for (int j = 0; j < ndone && !seen; j++) seen = strcmp(done[j], v.enum_type) == 0;
        if (seen || ndone == 32) continue;
        done[ndone++] = v.enum_type;
        fputs(fmi3 ? "    <EnumerationType" : "    <SimpleType", out);
        put_attribute(out, "name", v.enum_type);
        fputs(fmi3 ? ">\n" : ">\n      <Enumeration>\n", out);
        for (int j = 0; j < v.nlabels; j++) {
            fputs(fmi3 ? "      <Item" : "        <Item", out);
            put_attribute(out, "name", v.labels[j]);
            fprintf(out, " value=\"%d\"/>\n", j);
        }
        fputs(fmi3 ? "    </EnumerationType>\n" : "      </Enumeration>\n    </SimpleType>\n", out);
    }
    fputs("  </TypeDefinitions>\n", out);
}

static void put_variable(FILE *out, const fmu_variable_t *v)
{
    fputs("    <ScalarVariable", out);
    put_attribute(out, "name", v->name);
    fprintf(out, " valueReference=\"%u\"", v->vr);
    put_attribute(out, "description", v->description);
    put_attribute(out, "causality", causality_name(v->causality));
    put_attribute(out, "variability", variability_name(v->variability));
    /* parameters are set by their start value; outputs are calculated (the default, no start) */
    if (v->causality == FMU_PARAMETER) put_attribute(out, "initial", "exact");
    fputs(">\n      <", out);
    switch (v->type) {
    case FMU_REAL:
        fputs("Real", out);
        if (v->unit[0] != '\0') {
            fmu_unit_t u;
            fmu_unit_parse(v->unit, &u);
            put_attribute(out, "unit", u.name);
        }
        if (isfinite(v->min)) put_number(out, "min", v->min);
        if (isfinite(v->max)) put_number(out, "max", v->max);
        if (v->has_start) put_number(out, "start", v->start);
        break;
    case FMU_INTEGER:
        fputs("Integer", out);
        if (isfinite(v->min)) fprintf(out, " min=\"%d\"", (int)v->min);
        if (isfinite(v->max)) fprintf(out, " max=\"%d\"", (int)v->max);
        if (v->has_start) fprintf(out, " start=\"%d\"", (int)v->start);
        break;
    case FMU_ENUMERATION:
        fputs("Enumeration", out);
        put_attribute(out, "declaredType", v->enum_type);
        if (v->has_start) fprintf(out, " start=\"%d\"", (int)v->start);
        break;
    }
    fputs("/>\n    </ScalarVariable>\n", out);
}

/* FMI 3.0: the type is the element, its attributes on it. */
static void put_variable3(FILE *out, const fmu_variable_t *v)
{
    const char *element = v->type == FMU_REAL ? "Float64" : v->type == FMU_INTEGER ? "Int32" : "Enumeration";
    fprintf(out, "    <%s", element);
    put_attribute(out, "name", v->name);
    fprintf(out, " valueReference=\"%u\"", v->vr);
    put_attribute(out, "description", v->description);
    put_attribute(out, "causality", causality_name(v->causality));
    put_attribute(out, "variability", variability_name(v->variability));
    if (v->causality == FMU_PARAMETER) put_attribute(out, "initial", "exact");
    if (v->type == FMU_ENUMERATION) put_attribute(out, "declaredType", v->enum_type);
    if (v->type == FMU_REAL && v->unit[0] != '\0') {
        fmu_unit_t u;
        fmu_unit_parse(v->unit, &u);
        put_attribute(out, "unit", u.name);
    }
    if (v->type == FMU_REAL) {
        if (isfinite(v->min)) put_number(out, "min", v->min);
        if (isfinite(v->max)) put_number(out, "max", v->max);
        if (v->has_start) put_number(out, "start", v->start);
    } else {
        if (v->type == FMU_INTEGER && isfinite(v->min)) fprintf(out, " min=\"%d\"", (int)v->min);
        if (v->type == FMU_INTEGER && isfinite(v->max)) fprintf(out, " max=\"%d\"", (int)v->max);
        if (v->has_start) fprintf(out, " start=\"%d\"", (int)v->start);
    }
    fputs("/>\n", out);
}

/* The end of the second cycle of the default design, rounded up to 0.1 s: a stop time that shows
 * two whole cycles. */
static double two_cycles(int drive)
{
    dose_model_t *m = dose_model_new(drive);
    dose_cycle_t c;
    double end = 1.0;
    memset(&c, 0, sizeof c);
    c.size = sizeof c;
    if (m != NULL && dose_run_cycle(m, &c) == DOSE_OK && dose_run_cycle(m, &c) == DOSE_OK)
        end = ceil((c.t_start + c.duration) * 10.0) / 10.0;
    dose_model_free(m);
    return end;
}

/* The capability flags, as the FMU behaves (fmu/instance.c); FMI 2.0 lists the sources here. */
static void put_cosimulation(FILE *out, int drive, int fmi3, int nsources, char **sources)
{
    fputs("  <CoSimulation", out);
    char identifier[FMU_IDENTIFIER_SIZE];
    fmu_model_identifier(drive, identifier, sizeof identifier);
    put_attribute(out, "modelIdentifier", identifier);
    if (fmi3) {
        fputs(" canHandleVariableCommunicationStepSize=\"true\" canGetAndSetFMUState=\"true\""
              " canSerializeFMUState=\"true\" providesDirectionalDerivatives=\"false\""
              " providesAdjointDerivatives=\"false\" providesPerElementDependencies=\"false\""
              " maxOutputDerivativeOrder=\"0\" providesIntermediateUpdate=\"false\""
              " mightReturnEarlyFromDoStep=\"false\" canReturnEarlyAfterIntermediateUpdate=\"false\""
              " hasEventMode=\"false\" providesEvaluateDiscreteStates=\"false\"/>\n", out);
        return; /* the sources are in sources/buildDescription.xml */
    }
    fputs(" needsExecutionTool=\"false\" canHandleVariableCommunicationStepSize=\"true\""
          " canInterpolateInputs=\"false\" maxOutputDerivativeOrder=\"0\" canRunAsynchronuously=\"false\""
          " canBeInstantiatedOnlyOncePerProcess=\"false\" canNotUseMemoryManagementFunctions=\"false\""
          " canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" providesDirectionalDerivative=\"false\"", out);
    if (nsources == 0) {
        fputs("/>\n", out);
        return;
    }
    fputs(">\n    <SourceFiles>\n", out);
    for (int k = 0; k < nsources; k++) {
        fputs("      <File", out);
        put_attribute(out, "name", sources[k]);
        fputs("/>\n", out);
    }
    fputs("    </SourceFiles>\n  </CoSimulation>\n", out);
}

/* FMI 3.0's ModelStructure names the outputs by value reference. */
static int put_structure3(FILE *out, int drive, int n)
{
    fputs("  </ModelVariables>\n  <ModelStructure>\n", out);
    for (int pass = 0; pass < 2; pass++)
        for (int k = 0; k < n; k++) {
            fmu_variable_t v;
            fmu_variable_at(drive, k, &v);
            if (v.causality != FMU_OUTPUT) continue;
            if (pass == 0) fprintf(out, "    <Output valueReference=\"%u\" dependencies=\"\"/>\n", v.vr);
            else fprintf(out, "    <InitialUnknown valueReference=\"%u\"/>\n", v.vr);
        }
    fputs("  </ModelStructure>\n</fmiModelDescription>\n", out);
    return 0;
}

/* sources/buildDescription.xml of FMI 3.0: every file compiles as C99 with sources/ as the one
 * include directory. */
static int write_build_description(FILE *out, int drive, int nsources, char **sources)
{
    fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiBuildDescription fmiVersion=\"3.0\">\n"
          "  <BuildConfiguration", out);
    char identifier[FMU_IDENTIFIER_SIZE];
    fmu_model_identifier(drive, identifier, sizeof identifier);
    put_attribute(out, "modelIdentifier", identifier);
    put_attribute(out, "description", "libdose and its FMI layer; link with libm");
    fputs(">\n    <SourceFileSet language=\"C99\">\n", out);
    for (int k = 0; k < nsources; k++) {
        fputs("      <SourceFile", out);
        put_attribute(out, "name", sources[k]);
        fputs("/>\n", out);
    }
    fputs("      <IncludeDirectory name=\".\"/>\n    </SourceFileSet>\n    <Library name=\"m\" external=\"true\""
          " description=\"the C math library\"/>\n  </BuildConfiguration>\n</fmiBuildDescription>\n", out);
    return 0;
}

static int write_description(FILE *out, int drive, int fmi3, int nsources, char **sources)
{
    char guid[40];
    fmu_guid(drive, guid, sizeof guid);
    char model_name[80], description[400];
    snprintf(model_name, sizeof model_name, "libdose %s dosing pump", fmu_drive_name(drive));
    snprintf(description, sizeof description, "volumetric dosing pump with the %s drive (libdose %s): %s",
             fmu_drive_name(drive), dose_version_string(), fmu_drive_description(drive));
    fprintf(out, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"%s\"", fmi3 ? "3.0" : "2.0");
    put_attribute(out, "modelName", model_name);
    put_attribute(out, fmi3 ? "instantiationToken" : "guid", guid);
    put_attribute(out, "description", description);
    put_attribute(out, "author", "libdose");
    put_attribute(out, "version", dose_version_string());
    put_attribute(out, "license", "MIT");
    put_attribute(out, "generationTool", "libdose fmu/model_description");
    put_attribute(out, "variableNamingConvention", "structured");
    if (!fmi3) put_attribute(out, "numberOfEventIndicators", "0");
    fputs(">\n", out);
    put_cosimulation(out, drive, fmi3, nsources, sources);
    if (put_unit_definitions(out, drive) != 0) return -1;
    put_type_definitions(out, drive, fmi3);
    fputs("  <LogCategories>\n", out);
    for (int k = 0; k < FMU_N_LOG_CATEGORIES; k++) {
        fputs("    <Category", out);
        put_attribute(out, "name", fmu_log_category_name(k));
        put_attribute(out, "description", fmu_log_category_description(k));
        fputs("/>\n", out);
    }
    fputs("  </LogCategories>\n", out);
    double rtol = 1e-6;
    dose_model_t *m = dose_model_new(drive);
    if (m != NULL) dose_get(m, "solver.rtol", &rtol);
    dose_model_free(m);
    fputs("  <DefaultExperiment startTime=\"0\"", out);
    put_number(out, "stopTime", two_cycles(drive));
    put_number(out, "tolerance", rtol);
    fputs(" stepSize=\"0.001\"/>\n", out);

    fputs("  <ModelVariables>\n", out);
    int n = fmu_variable_count(drive);
    for (int k = 0; k < n; k++) {
        fmu_variable_t v;
        fmu_variable_at(drive, k, &v);
        if (fmi3) {
            put_variable3(out, &v);
            continue;
        }
        fprintf(out, "    <!-- index %d -->\n", k + 1);
        put_variable(out, &v);
    }
    if (fmi3) return put_structure3(out, drive, n);
    fputs("  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n", out);
    /* the outputs are the state at the communication point: no input reaches them within a step */
    for (int k = 0; k < n; k++) {
        fmu_variable_t v;
        fmu_variable_at(drive, k, &v);
        if (v.causality == FMU_OUTPUT) fprintf(out, "      <Unknown index=\"%d\" dependencies=\"\"/>\n", k + 1);
    }
    fputs("    </Outputs>\n    <InitialUnknowns>\n", out);
    for (int k = 0; k < n; k++) {
        fmu_variable_t v;
        fmu_variable_at(drive, k, &v);
        if (v.causality == FMU_OUTPUT) fprintf(out, "      <Unknown index=\"%d\"/>\n", k + 1);
    }
    fputs("    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n", out);
    return 0;
}

/* The drives of the library, one name a line: the Makefile builds one FMU of each. */
static int list_drives(FILE *out)
{
    for (int d = 0; d < dose_drive_count(); d++) fprintf(out, "%s\n", fmu_drive_name(d));
    return 0;
}

int main(int argc, char **argv)
{
    int drive = argc >= 3 ? dose_drive_find(argv[2]) : DOSE_EUNKNOWN;
    int listing = argc == 2 && strcmp(argv[1], "drives") == 0;
    if (!listing && (argc < 3 || (strcmp(argv[1], "fmi2") != 0 && strcmp(argv[1], "fmi3") != 0 &&
                                  strcmp(argv[1], "build") != 0))) {
        fprintf(stderr, "usage: model_description fmi2|fmi3|build DRIVE [SOURCE_FILE ...]\n"
                        "       model_description drives   (the drives, one name a line)\n");
        return 2;
    }
    if (!listing && drive < 0) {
        fprintf(stderr, "model_description: \"%s\" is not a drive of this library (model_description drives)\n",
                argv[2]);
        return 2;
    }
    int rc = listing ? list_drives(stdout)
             : strcmp(argv[1], "build") == 0
                 ? write_build_description(stdout, drive, argc - 3, argv + 3)
                 : write_description(stdout, drive, strcmp(argv[1], "fmi3") == 0, argc - 3, argv + 3);
    if (rc != 0) return 1;
    if (fflush(stdout) != 0 || ferror(stdout)) {
        perror("model_description: writing the description");
        return 1;
    }
    return 0;
}
