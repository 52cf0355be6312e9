/*
 * gen_model_description.c -- writes modelDescription.xml for the model it is
 * linked with, from the model's own variable table (the single source of
 * truth for names, value references, causality, variability, start values
 * and units). Build-time tool; not part of the FMU.
 *
 * usage: gen_model_description [--fmi3] [--tool=NAME] SOURCE.c... > modelDescription.xml
 *        gen_model_description --terminals > terminalsAndIcons.xml   (FMI 3.0)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"

static void xml_text(const char *s)
{
    for (; *s; ++s) {
        switch (*s) {
        case '&': fputs("&amp;", stdout); break;
        case '<': fputs("&lt;", stdout); break;
        case '>': fputs("&gt;", stdout); break;
        case '"': fputs("&quot;", stdout); break;
        default: putchar(*s);
        }
    }
}

/* Shortest decimal that reads back as the same double. */
static void real(double x)
{
    char b[40];
    for (int p = 1; p <= 17; ++p) {
        snprintf(b, sizeof b, "%.*g", p, x);
        if (strtod(b, NULL) == x) break;
    }
    fputs(b, stdout);
}

static const char *causality(gf_causality c)
{
    switch (c) {
    case GF_INDEPENDENT: return "independent";
    case GF_PARAMETER: return "parameter";
    case GF_CALCULATED_PARAMETER: return "calculatedParameter";
    case GF_INPUT: return "input";
    case GF_OUTPUT: return "output";
    default: return "local";
    }
}

static const char *variability(gf_variability v)
{
    switch (v) {
    case GF_CONSTANT: return "constant";
    case GF_FIXED: return "fixed";
    case GF_TUNABLE: return "tunable";
    case GF_DISCRETE: return "discrete";
    default: return "continuous";
    }
}

static void start_value(const gf_variable *v);

static void print_real_attr(const char *name, double x)
{
    printf(" %s=\"", name);
    real(x);
    printf("\"");
}

/* The project's metadata, the same for every model (LICENSE at the top of the repository; every FMU carries it
 * in documentation/licenses/). */
#define GF_AUTHOR "the gearfmu developers"
#define GF_COPYRIGHT "Copyright (c) 2026 the gearfmu developers"
#define GF_LICENSE "MIT License (documentation/licenses/LICENSE.txt)"

static void header(const gf_model *m, int v3, const char *tool, const char *date, int me)
{
    printf("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    printf("<fmiModelDescription\n  fmiVersion=\"%s\"\n  modelName=\"%s\"\n  %s=\"%s\"\n  description=\"",
           v3 ? "3.0" : "2.0", m->model_name, v3 ? "instantiationToken" : "guid", m->guid);
    xml_text(m->description);
    printf("\"\n  author=\"%s\"\n  version=\"%s\"\n  copyright=\"%s\"\n  license=\"%s\"\n  generationTool=\"",
           GF_AUTHOR, m->version, GF_COPYRIGHT, GF_LICENSE);
    xml_text(tool);
    if (date != NULL) {
        printf("\"\n  generationDateAndTime=\"");
        xml_text(date);
    }
    printf("\"\n  variableNamingConvention=\"flat\"");
    if (!v3) printf("\n  numberOfEventIndicators=\"%zu\"", me ? m->n_z : 0);
    printf(">\n\n");
}

/* FMI 3.0 <ModelExchange>: no event mode of its own beyond the contact switchings (event indicators), no time
 * events, directional derivatives exact from the piecewise-linear law. */
static void model_exchange3(const gf_model *m)
{
    printf("  <ModelExchange\n    modelIdentifier=\"%s\"\n"
           "    canGetAndSetFMUState=\"true\"\n"
           "    canSerializeFMUState=\"true\"\n"
           "    providesDirectionalDerivatives=\"true\"\n"
           "    providesAdjointDerivatives=\"false\"\n"
           "    needsCompletedIntegratorStep=\"true\"\n"
           "    providesEvaluateDiscreteStates=\"false\"/>\n\n", m->model_identifier);
}

static void source_files(int n_files, char **files)
{
    if (n_files <= 0) return;
    printf("    <SourceFiles>\n");
    for (int i = 0; i < n_files; ++i) printf("      <File name=\"%s\"/>\n", files[i]);
    printf("    </SourceFiles>\n");
}

static void model_exchange(const gf_model *m, int n_files, char **files)
{
    printf("  <ModelExchange\n    modelIdentifier=\"%s\"\n"
           "    completedIntegratorStepNotNeeded=\"false\"\n"
           "    canBeInstantiatedOnlyOncePerProcess=\"false\"\n"
           "    canNotUseMemoryManagementFunctions=\"false\"\n"
           "    canGetAndSetFMUstate=\"true\"\n"
           "    canSerializeFMUstate=\"true\"\n"
           "    providesDirectionalDerivative=\"true\">\n", m->model_identifier);
    source_files(n_files, files);
    printf("  </ModelExchange>\n\n");
}

static void co_simulation3(const gf_model *m)
{
    printf("  <CoSimulation\n    modelIdentifier=\"%s\"\n"
           "    canHandleVariableCommunicationStepSize=\"true\"\n"
           "    canGetAndSetFMUState=\"true\"\n"
           "    canSerializeFMUState=\"true\"\n"
           "    providesDirectionalDerivatives=\"false\"\n"
           "    providesAdjointDerivatives=\"false\"\n"
           "    hasEventMode=\"false\"\n"
           "    maxOutputDerivativeOrder=\"0\"\n"
           "    providesIntermediateUpdate=\"false\"\n"
           "    canReturnEarlyAfterIntermediateUpdate=\"false\"/>\n\n", m->model_identifier);
}

static void co_simulation(const gf_model *m, int n_files, char **files)
{
    printf("  <CoSimulation\n    modelIdentifier=\"%s\"\n"
           "    canHandleVariableCommunicationStepSize=\"true\"\n"
           "    canInterpolateInputs=\"%s\"\n"
           "    maxOutputDerivativeOrder=\"0\"\n"
           "    canRunAsynchronuously=\"false\"\n"
           "    canBeInstantiatedOnlyOncePerProcess=\"false\"\n"
           "    canNotUseMemoryManagementFunctions=\"false\"\n"
           "    canGetAndSetFMUstate=\"true\"\n"
           "    canSerializeFMUstate=\"true\"\n"
           "    providesDirectionalDerivative=\"false\">\n", m->model_identifier,
           m->set_input_derivative ? "true" : "false");
    source_files(n_files, files);
    printf("  </CoSimulation>\n\n");
}

static void display_units(const gf_model *m, const gf_unit *u)
{
    for (size_t j = 0; j < m->n_display_units; ++j) {
        const gf_display_unit *du = &m->display_units[j];
        if (strcmp(du->unit, u->name) != 0) continue;
        printf("      <DisplayUnit name=\"");
        xml_text(du->name);
        printf("\"");
        print_real_attr("factor", du->factor);
        if (du->offset != 0.0) print_real_attr("offset", du->offset);
        printf("/>\n");
    }
}

static void unit_definitions(const gf_model *m)
{
    if (m->n_units == 0) return; /* the schemas require at least one Unit in UnitDefinitions */
    printf("  <UnitDefinitions>\n");
    for (size_t i = 0; i < m->n_units; ++i) {
        const gf_unit *u = &m->units[i];
        printf("    <Unit name=\"");
        xml_text(u->name);
        printf("\">\n      <BaseUnit");
        if (u->kg) printf(" kg=\"%d\"", u->kg);
        if (u->m) printf(" m=\"%d\"", u->m);
        if (u->s) printf(" s=\"%d\"", u->s);
        if (u->K) printf(" K=\"%d\"", u->K);
        if (u->rad) printf(" rad=\"%d\"", u->rad);
        if (u->factor != 1.0) print_real_attr("factor", u->factor);
        if (u->offset != 0.0) print_real_attr("offset", u->offset);
        printf("/>\n");
        display_units(m, u);
        printf("    </Unit>\n");
    }
    printf("  </UnitDefinitions>\n\n");
}

static void log_categories_and_experiment(const gf_model *m)
{
    printf("  <LogCategories>\n"
           "    <Category name=\"logStatusError\" description=\"Errors: rejected calls and values\"/>\n"
           "    <Category name=\"logStatusDiscard\" description=\"Discarded steps (unbounded motion)\"/>\n"
           "    <Category name=\"logStatusWarning\" description=\"Warnings\"/>\n"
           "    <Category name=\"logCalls\" description=\"Every FMI call (debug logging)\"/>\n"
           "  </LogCategories>\n\n");
    printf("  <DefaultExperiment");
    print_real_attr("startTime", m->experiment.start);
    print_real_attr("stopTime", m->experiment.stop);
    print_real_attr("stepSize", m->experiment.step);
    printf("/>\n\n");
}

/* The space-separated names of the variables with `role`, as an attribute (none: nothing). */
static void role_attr(const gf_model *m, const char *attr, unsigned role)
{
    int first = 1;
    for (size_t i = 0; i < m->n_vars; ++i) {
        if (!(m->vars[i].flags & role)) continue;
        printf(first ? " %s=\"" : " ", attr);
        xml_text(m->vars[i].name);
        first = 0;
    }
    if (!first) printf("\"");
}

/* What the variables mean to analysis tools (gearfmu reads it; other tools ignore it). */
static void vendor_annotations(const gf_model *m, int v3)
{
    static const struct { const char *attr; unsigned role; } roles[] = {
        { "state", GF_ROLE_STATE }, { "initialState", GF_ROLE_INITIAL_STATE },
        { "exponents", GF_ROLE_EXPONENT }, { "contact", GF_ROLE_CONTACT }, { "force", GF_ROLE_FORCE },
        { "clearance", GF_ROLE_CLEARANCE }, { "frequency", GF_ROLE_FREQUENCY },
        { "temperature", GF_ROLE_TEMPERATURE }, { "key", GF_ROLE_KEY },
        { "stm", GF_ROLE_STM }, { "extremes", GF_ROLE_EXTREMES }, { "tangents", GF_ROLE_TANGENTS },
        { "damping", GF_ROLE_DAMPING },
    };
    printf(v3 ? "  <Annotations>\n    <Annotation type=\"gearfmu\">\n      <Roles"
              : "  <VendorAnnotations>\n    <Tool name=\"gearfmu\">\n      <Roles");
    for (size_t i = 0; i < sizeof roles / sizeof roles[0]; ++i) role_attr(m, roles[i].attr, roles[i].role);
    if (m->tolerance_vr >= 0) {
        printf(" tolerance=\"");
        xml_text(m->vars[m->tolerance_vr].name);
        printf("\"");
    }
    printf(v3 ? "/>\n    </Annotation>\n  </Annotations>\n\n" : "/>\n    </Tool>\n  </VendorAnnotations>\n\n");
}

/* min or max of a Real or Integer variable, where the table sets one. */
static void bound_attr(const char *name, double x, gf_type type)
{
    if (type == GF_BOOLEAN || !isfinite(x)) return;
    if (type == GF_REAL) print_real_attr(name, x);
    else printf(" %s=\"%d\"", name, (int)x);
}

/* The value reference of the state whose derivative variable i is (Model Exchange), or -1. */
static long state_of_derivative(const gf_model *m, size_t i)
{
    for (size_t k = 0; k < m->n_x; ++k)
        if (m->dx_vr[k] == i) return (long)m->x_vr[k];
    return -1;
}

/* A variable's description; the outputs only Co-Simulation computes say so. */
static void description(const gf_variable *v)
{
    xml_text(v->description);
    if (v->flags & GF_CS_ONLY) xml_text(" (Co-Simulation only: NaN under Model Exchange)");
}

/* `me`: 0 no Model Exchange interface, 1 ME beside Co-Simulation, ME_ONLY Model Exchange alone. An FMU without
 * Co-Simulation declares the outputs only Co-Simulation computes as local variables (read NaN, never an output an
 * importer must fetch: OMSimulator refuses a NaN output). */
enum { ME_ONLY = 2 };
static gf_causality causality_of(const gf_variable *v, int me)
{
    return (me == ME_ONLY && (v->flags & GF_CS_ONLY) && v->causality == GF_OUTPUT) ? GF_LOCAL : v->causality;
}

static void type_element(const gf_model *m, size_t i, int me)
{
    const gf_variable *v = &m->vars[i];
    const int has_start = v->causality == GF_PARAMETER || v->causality == GF_INPUT;
    printf("      <%s", v->type == GF_REAL ? "Real" : v->type == GF_INTEGER ? "Integer" : "Boolean");
    const long state = me ? state_of_derivative(m, i) : -1;
    if (state >= 0) printf(" derivative=\"%ld\"", state + 1);
    if (v->unit) printf(" unit=\"%s\"", v->unit);
    if (v->display_unit) printf(" displayUnit=\"%s\"", v->display_unit);
    bound_attr("min", v->min, v->type);
    bound_attr("max", v->max, v->type);
    if (has_start) start_value(v);
    printf("/>\n");
}

static void model_variables(const gf_model *m, int me)
{
    printf("  <ModelVariables>\n");
    for (size_t i = 0; i < m->n_vars; ++i) {
        const gf_variable *v = &m->vars[i];
        printf("    <!-- index %zu -->\n    <ScalarVariable name=\"", i + 1);
        xml_text(v->name);
        const gf_causality cz = causality_of(v, me);
        printf("\" valueReference=\"%zu\" causality=\"%s\" variability=\"%s\"", i, causality(cz),
               variability(v->variability));
        if (cz == GF_PARAMETER) printf(" initial=\"exact\"");
        if (cz == GF_OUTPUT) printf(" initial=\"calculated\"");
        printf(" description=\"");
        description(v);
        printf("\">\n");
        type_element(m, i, me);
        printf("    </ScalarVariable>\n");
    }
    printf("  </ModelVariables>\n\n");
}

static void start_value(const gf_variable *v)
{
    printf(" start=\"");
    if (v->type == GF_REAL) real(v->start);
    else if (v->type == GF_INTEGER) printf("%d", (int)v->start);
    else printf("%s", v->start != 0.0 ? "true" : "false");
    printf("\"");
}

/* FMI 3.0: one element per variable (Float64, Int32, Boolean), and the independent variable time with the
 * value reference after the model table's (the FMI 3.0 layer answers it). */
static void model_variables3(const gf_model *m, int me)
{
    printf("  <ModelVariables>\n");
    for (size_t i = 0; i < m->n_vars; ++i) {
        const gf_variable *v = &m->vars[i];
        printf("    <%s name=\"", v->type == GF_REAL ? "Float64" : v->type == GF_INTEGER ? "Int32" : "Boolean");
        xml_text(v->name);
        printf("\" valueReference=\"%zu\" description=\"", i);
        description(v);
        const gf_causality cz = causality_of(v, me);
        printf("\" causality=\"%s\" variability=\"%s\"", causality(cz), variability(v->variability));
        const long state = me ? state_of_derivative(m, i) : -1;
        if (state >= 0) printf(" derivative=\"%ld\"", state);
        if (cz == GF_PARAMETER) printf(" initial=\"exact\"");
        if (cz == GF_OUTPUT) printf(" initial=\"calculated\"");
        if (cz == GF_PARAMETER || cz == GF_INPUT) start_value(v);
        if (v->unit) printf(" unit=\"%s\"", v->unit);
        if (v->display_unit) printf(" displayUnit=\"%s\"", v->display_unit);
        bound_attr("min", v->min, v->type);
        bound_attr("max", v->max, v->type);
        printf("/>\n");
    }
    printf("    <Float64 name=\"time\" valueReference=\"%zu\" description=\"Simulation time\" "
           "causality=\"independent\" variability=\"continuous\"/>\n", m->n_vars);
    printf("  </ModelVariables>\n\n");
}

/* The dependency entry of output `name`, or NULL (it depends on nothing). */
static const gf_dependency *dependency_of(const gf_model *m, const char *name)
{
    for (size_t k = 0; k < m->n_dependencies; ++k)
        if (strcmp(m->dependencies[k].output, name) == 0) return &m->dependencies[k];
    return NULL;
}

/* What a dependency list may name: the inputs (an output's direct feedthrough in Co-Simulation), the inputs
 * and the continuous states (an output or derivative under Model Exchange), or the parameters and inputs (an
 * initial unknown). */
typedef enum { DEP_INPUTS, DEP_ME, DEP_INITIAL } dep_kind;

static int is_state(const gf_model *m, size_t i)
{
    for (size_t k = 0; k < m->n_x; ++k)
        if (m->x_vr[k] == i) return 1;
    return 0;
}

/* The index (1-based) of variable `name` of length len; exits on an unknown name or a wrong causality. */
static size_t index_of(const gf_model *m, const char *name, size_t len, dep_kind kind)
{
    static const char *const what[] = { "an input", "an input or a continuous state", "a parameter or input" };
    for (size_t i = 0; i < m->n_vars; ++i) {
        const gf_variable *v = &m->vars[i];
        if (strlen(v->name) != len || strncmp(v->name, name, len) != 0) continue;
        const int input = v->causality == GF_INPUT;
        const int ok = kind == DEP_INPUTS ? input
                     : kind == DEP_ME ? (input || is_state(m, i)) : (input || v->causality == GF_PARAMETER);
        if (!ok) break;
        return i + 1;
    }
    fprintf(stderr, "gen_model_description: dependency '%.*s' is not %s of %s\n", (int)len, name, what[kind],
            m->model_name);
    exit(2);
}

/* One unknown with its dependencies (names in `list`; NULL: none), in increasing order: FMI 2.0 names
 * variables by 1-based index, FMI 3.0 by value reference (index - 1). */
static void unknown(const gf_model *m, const char *element, int v3, size_t index, const char *list, dep_kind kind)
{
    size_t idx[64], n = 0;
    for (const char *p = list ? list : ""; *p;) {
        while (*p == ' ') ++p;
        const size_t len = strcspn(p, " ");
        if (len == 0) break;
        if (n == 64) { fprintf(stderr, "gen_model_description: too many dependencies\n"); exit(2); }
        const size_t i = index_of(m, p, len, kind);
        size_t k = n++;
        for (; k > 0 && idx[k - 1] > i; --k) idx[k] = idx[k - 1]; /* insertion sort */
        idx[k] = i;
        p += len;
    }
    const size_t base = v3 ? 1 : 0;
    printf("      <%s %s=\"%zu\" dependencies=\"", element, v3 ? "valueReference" : "index", index - base);
    for (size_t k = 0; k < n; ++k) printf(k ? " %zu" : "%zu", idx[k] - base);
    printf("\" dependenciesKind=\"");
    for (size_t k = 0; k < n; ++k) printf(k ? " dependent" : "dependent");
    printf("\"/>\n");
}

/* The Model Exchange dependency entry of variable `name`, or NULL. */
static const gf_dependency *me_dependency_of(const gf_model *m, const char *name)
{
    for (size_t k = 0; k < m->n_me_dependencies; ++k)
        if (strcmp(m->me_dependencies[k].output, name) == 0) return &m->me_dependencies[k];
    return NULL;
}

/* An output's (or derivative's) entry: under Model Exchange its ME entry where it has one. */
static const gf_dependency *entry_of(const gf_model *m, const char *name, int me)
{
    const gf_dependency *d = me ? me_dependency_of(m, name) : NULL;
    return d ? d : dependency_of(m, name);
}

/* Is variable i a derivative that is not itself an output (the initial unknowns list it beside the outputs)? */
static int extra_initial(const gf_model *m, size_t i, int me)
{
    return me && causality_of(&m->vars[i], me) != GF_OUTPUT && state_of_derivative(m, i) >= 0;
}

static void outputs_and_derivatives(const gf_model *m, int v3, int me)
{
    for (size_t i = 0; i < m->n_vars; ++i) {
        if (causality_of(&m->vars[i], me) != GF_OUTPUT) continue;
        const gf_dependency *d = entry_of(m, m->vars[i].name, me);
        unknown(m, v3 ? "Output" : "Unknown", v3, i + 1, d ? d->inputs : NULL, me ? DEP_ME : DEP_INPUTS);
    }
    if (!me) return;
    if (!v3) printf(m->n_x ? "    </Outputs>\n    <Derivatives>\n" : "    </Outputs>\n"); /* none: no element */
    for (size_t k = 0; k < m->n_x; ++k) {
        const gf_dependency *d = entry_of(m, m->vars[m->dx_vr[k]].name, me);
        unknown(m, v3 ? "ContinuousStateDerivative" : "Unknown", v3, m->dx_vr[k] + 1, d ? d->inputs : NULL, DEP_ME);
    }
    if (!v3) printf(m->n_x ? "    </Derivatives>\n    <InitialUnknowns>\n" : "    <InitialUnknowns>\n");
}

static void model_structure(const gf_model *m, int v3, int me)
{
    printf(v3 ? "  <ModelStructure>\n" : "  <ModelStructure>\n    <Outputs>\n");
    outputs_and_derivatives(m, v3, me);
    if (!v3 && !me) printf("    </Outputs>\n    <InitialUnknowns>\n");
    for (size_t i = 0; i < m->n_vars; ++i) {
        if (causality_of(&m->vars[i], me) != GF_OUTPUT && !extra_initial(m, i, me)) continue;
        const gf_dependency *d = entry_of(m, m->vars[i].name, me);
        unknown(m, v3 ? "InitialUnknown" : "Unknown", v3, i + 1, d ? d->initial : NULL, DEP_INITIAL);
    }
    for (size_t k = 0; v3 && me && k < m->n_z; ++k) {
        const gf_dependency *d = entry_of(m, m->vars[m->z_vr[k]].name, me);
        unknown(m, "EventIndicator", v3, m->z_vr[k] + 1, d ? d->inputs : NULL, DEP_ME);
    }
    printf(v3 ? "  </ModelStructure>\n\n" : "    </InitialUnknowns>\n  </ModelStructure>\n\n");
}

/* Every dependency entry names an output (a typo must not pass silently). */
static void check_dependencies(const gf_model *m)
{
    for (size_t k = 0; k < m->n_dependencies; ++k) {
        const char *name = m->dependencies[k].output;
        size_t i = 0;
        while (i < m->n_vars && (strcmp(m->vars[i].name, name) != 0 || m->vars[i].causality != GF_OUTPUT)) ++i;
        if (i == m->n_vars) {
            fprintf(stderr, "gen_model_description: dependency entry '%s' is not an output of %s\n", name,
                    m->model_name);
            exit(2);
        }
    }
}

/* The index of the variable called `name`, or exit (a terminal must name a variable of the model). */
static size_t variable_named(const gf_model *m, const char *name, const char *terminal)
{
    for (size_t i = 0; i < m->n_vars; ++i)
        if (strcmp(m->vars[i].name, name) == 0) return i;
    fprintf(stderr, "gen_model_description: terminal %s names '%s', no variable of %s\n", terminal, name,
            m->model_name);
    exit(2);
}

/* A flow member must be a Real input or output; a signal any input or output. */
static void check_member(const gf_model *m, const gf_terminal *t, const gf_terminal_member *mb)
{
    const gf_variable *v = &m->vars[variable_named(m, mb->variable, t->name)];
    const int flow = strcmp(mb->kind, "inflow") == 0 || strcmp(mb->kind, "outflow") == 0;
    const int io = v->causality == GF_INPUT || v->causality == GF_OUTPUT;
    if (io && (flow ? v->type == GF_REAL : strcmp(mb->kind, "signal") == 0)) return;
    fprintf(stderr, "gen_model_description: terminal %s: member %s (%s) cannot be of kind %s\n", t->name,
            mb->variable, causality(v->causality), mb->kind);
    exit(2);
}

/* FMI 3.0 terminalsAndIcons/terminalsAndIcons.xml: the model's terminals, members matched by name ("bus"). */
static void terminals_and_icons(const gf_model *m)
{
    printf("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
           "<!-- Terminal kinds (causal connectors; each member is one FMU variable):\n"
           "  %s: a rotational flange as signals. phi [rad] and w [rad/s] are the shaft's angle and speed\n"
           "    (Modelica.Mechanics.Rotational.Interfaces.Flange: phi = flange.phi, w = der(flange.phi)), tau [N.m]\n"
           "    the torque on the shaft, a flow: inflow where this FMU receives it (flange.tau of this component),\n"
           "    outflow where it applies it to the connected shaft. An outflow connects to an inflow of equal value.\n"
           "  %s: a heat port as signals. dT [K] is the temperature rise over ambient\n"
           "    (Modelica.Thermal.HeatTransfer.Interfaces.HeatPort: port.T = T_ambient + dT), Q_flow [W] the heat flow,\n"
           "    inflow into / outflow out of this FMU (port.Q_flow). -->\n"
           "<fmiTerminalsAndIcons fmiVersion=\"3.0\">\n  <Terminals>\n", GF_FLANGE, GF_HEAT_PORT);
    for (size_t i = 0; i < m->n_terminals; ++i) {
        const gf_terminal *t = &m->terminals[i];
        printf("    <Terminal name=\"%s\" matchingRule=\"bus\" terminalKind=\"%s\" description=\"", t->name,
               t->kind);
        xml_text(t->description);
        printf("\">\n");
        for (size_t k = 0; k < t->n_members; ++k) {
            const gf_terminal_member *mb = &t->members[k];
            check_member(m, t, mb);
            printf("      <TerminalMemberVariable variableName=\"%s\" memberName=\"%s\" variableKind=\"%s\"/>\n",
                   mb->variable, mb->member, mb->kind);
        }
        printf("    </Terminal>\n");
    }
    printf("  </Terminals>\n</fmiTerminalsAndIcons>\n");
}

/* <ModelExchange> and <CoSimulation>, in the schemas' order. */
static void interfaces(const gf_model *m, int v3, int cs, int me, int n_files, char **files)
{
    if (me && v3) model_exchange3(m);
    if (me && !v3) model_exchange(m, n_files, files);
    if (cs && v3) co_simulation3(m);
    if (cs && !v3) co_simulation(m, n_files, files);
}

/* usage: gen_model_description [--fmi3] [--kind=cs|me|both] [--tool=NAME] [--date=DATETIME] SOURCE.c...
 *   FMI 2.0 lists the sources in <SourceFiles>; NAME: the generationTool, "gearfmu" by default; DATETIME: the
 *   generationDateAndTime (xs:dateTime, e.g. 2026-12-24T00:00:00Z; left out without it); the kind: which
 *   interfaces the description declares (Co-Simulation by default). */
/* The value of option NAME (e.g. "--tool=") at argv[*first], advancing *first; otherwise fallback. */
static const char *option(int argc, char **argv, int *first, const char *name, const char *fallback)
{
    const size_t n = strlen(name);
    if (*first < argc && strncmp(argv[*first], name, n) == 0) return argv[(*first)++] + n;
    return fallback;
}

static void model_description(const gf_model *m, int v3, int cs, int me, const char *tool, const char *date,
                              int n_files, char **files)
{
    header(m, v3, tool, date, me);
    interfaces(m, v3, cs, me, n_files, files);
    unit_definitions(m);
    log_categories_and_experiment(m);
    if (!v3) vendor_annotations(m, 0);
    if (v3) model_variables3(m, me);
    else model_variables(m, me);
    check_dependencies(m);
    model_structure(m, v3, me);
    if (v3) vendor_annotations(m, 1); /* FMI 3.0: <Annotations> close the description */
    printf("</fmiModelDescription>\n");
}

int main(int argc, char **argv)
{
    const gf_model *m = gf_model_definition();
    if (argc > 1 && strcmp(argv[1], "--terminals") == 0) {
        terminals_and_icons(m);
        return 0;
    }
    int first = 1;
    const int v3 = argc > first && strcmp(argv[first], "--fmi3") == 0;
    first += v3;
    const char *kind = option(argc, argv, &first, "--kind=", "cs");
    const int cs = strcmp(kind, "me") != 0, me = strcmp(kind, "cs") == 0 ? 0 : cs ? 1 : ME_ONLY;
    if (me && !m->me_eval) {
        fprintf(stderr, "gen_model_description: %s has no Model Exchange interface\n", m->model_name);
        return 2;
    }
    const char *tool = option(argc, argv, &first, "--tool=", "gearfmu");
    const char *date = option(argc, argv, &first, "--date=", NULL);
    model_description(m, v3, cs, me, tool, date, argc - first, argv + first);
    return 0;
}
