/*
 * gen_model_description.c -- writes modelDescription.xml for the model it is
 * linked with, from the model's own variable table (the single source of
 * truth for names, value references, causality, variability, start values
 * and units). Build-time tool; not part of the FMU.
 *
 * usage: gen_model_description SOURCE.c... > modelDescription.xml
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

int main(int argc, char **argv)
{
    const gf_model *m = gf_model_definition();
    const double pi = 3.14159265358979323846;

    printf("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    printf("<fmiModelDescription\n  fmiVersion=\"2.0\"\n  modelName=\"%s\"\n  guid=\"%s\"\n  description=\"",
           m->model_name, m->guid);
    xml_text(m->description);
    printf("\"\n  version=\"%s\"\n  generationTool=\"gearfmu\"\n  variableNamingConvention=\"flat\"\n"
           "  numberOfEventIndicators=\"0\">\n\n", m->version);

    printf("  <CoSimulation\n    modelIdentifier=\"%s\"\n"
           "    canHandleVariableCommunicationStepSize=\"true\"\n"
           "    canInterpolateInputs=\"false\"\n"
           "    maxOutputDerivativeOrder=\"0\"\n"
           "    canRunAsynchronuously=\"false\"\n"
           "    canBeInstantiatedOnlyOncePerProcess=\"false\"\n"
           "    canNotUseMemoryManagementFunctions=\"false\"\n"
           "    canGetAndSetFMUstate=\"true\"\n"
           "    canSerializeFMUstate=\"true\"\n"
           "    providesDirectionalDerivative=\"false\">\n", m->model_identifier);
    if (argc > 1) {
        printf("    <SourceFiles>\n");
        for (int i = 1; i < argc; ++i) printf("      <File name=\"%s\"/>\n", argv[i]);
        printf("    </SourceFiles>\n");
    }
    printf("  </CoSimulation>\n\n");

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
        if (u->factor != 1.0) { printf(" factor=\""); real(u->factor); printf("\""); }
        if (u->offset != 0.0) { printf(" offset=\""); real(u->offset); printf("\""); }
        printf("/>\n");
        for (size_t j = 0; j < m->n_display_units; ++j) {
            const gf_display_unit *du = &m->display_units[j];
            if (strcmp(du->unit, u->name) != 0) continue;
            printf("      <DisplayUnit name=\"");
            xml_text(du->name);
            printf("\" factor=\"");
            real(du->factor);
            printf("\"");
            if (du->offset != 0.0) { printf(" offset=\""); real(du->offset); printf("\""); }
            printf("/>\n");
        }
        printf("    </Unit>\n");
    }
    printf("  </UnitDefinitions>\n\n");

    printf("  <LogCategories>\n"
           "    <Category name=\"logStatusError\" description=\"Errors: rejected calls and values\"/>\n"
           "    <Category name=\"logStatusDiscard\" description=\"Discarded steps (unbounded motion)\"/>\n"
           "    <Category name=\"logStatusWarning\" description=\"Warnings\"/>\n"
           "    <Category name=\"logCalls\" description=\"Every FMI call (debug logging)\"/>\n"
           "  </LogCategories>\n\n");

    printf("  <DefaultExperiment startTime=\"0\" stopTime=\"");
    real(20.0 * pi);
    printf("\" stepSize=\"");
    real(2.0 * pi / 50.0);
    printf("\"/>\n\n  <ModelVariables>\n");

    for (size_t i = 0; i < m->n_vars; ++i) {
        const gf_variable *v = &m->vars[i];
        printf("    <!-- index %zu -->\n    <ScalarVariable name=\"", i + 1);
        xml_text(v->name);
        printf("\" valueReference=\"%zu\" causality=\"%s\" variability=\"%s\"", i, causality(v->causality),
               variability(v->variability));
        const int has_start = v->causality == GF_PARAMETER || v->causality == GF_INPUT;
        if (v->causality == GF_PARAMETER) printf(" initial=\"exact\"");
        if (v->causality == GF_OUTPUT) printf(" initial=\"calculated\"");
        printf(" description=\"");
        xml_text(v->description);
        printf("\">\n      <%s", v->type == GF_REAL ? "Real" : v->type == GF_INTEGER ? "Integer" : "Boolean");
        if (v->unit) printf(" unit=\"%s\"", v->unit);
        if (v->display_unit) printf(" displayUnit=\"%s\"", v->display_unit);
        if (has_start) {
            printf(" start=\"");
            if (v->type == GF_REAL) real(v->start);
            else if (v->type == GF_INTEGER) printf("%d", (int)v->start);
            else printf("%s", v->start != 0.0 ? "true" : "false");
            printf("\"");
        }
        printf("/>\n    </ScalarVariable>\n");
    }
    printf("  </ModelVariables>\n\n  <ModelStructure>\n    <Outputs>\n");
    for (size_t i = 0; i < m->n_vars; ++i)
        if (m->vars[i].causality == GF_OUTPUT) printf("      <Unknown index=\"%zu\"/>\n", i + 1);
    printf("    </Outputs>\n    <InitialUnknowns>\n");
    for (size_t i = 0; i < m->n_vars; ++i)
        if (m->vars[i].causality == GF_OUTPUT) printf("      <Unknown index=\"%zu\"/>\n", i + 1);
    printf("    </InitialUnknowns>\n  </ModelStructure>\n\n</fmiModelDescription>\n");
    return 0;
}
