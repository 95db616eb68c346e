/* FMI 2.0 Model Exchange of a hiirs physical model (written by `hiirs export fmu`).
 *
 * The right-hand side is the assembled system's semilinear form
 *     dz/dt = A z + B u + c + P phi(P' z)
 * with A, B, c and the states S = P' z the nonlinear laws read and write given by
 * model_data.h, and phi the nonlinear law groups (check-valve batches, gas
 * accumulators and orifices: the bypass orifice, the relief valve) evaluated term by
 * term as hiirs.laws.kernels.laws_on_s does.
 * The outputs are y = C z + D u + e, then each motor's electrical power k w^2 of its
 * speed output, then their sum (when there is a motor).
 *
 * Value references: 0..NX-1 the states, NX..2NX-1 their derivatives, 2NX..2NX+NU-1 the
 * inputs u = [road elevations, road rates], then the outputs.
 *
 * The FMI types are declared here as the FMI 2.0 standard headers declare them, so that
 * the file compiles alone: cc -shared -fPIC -O2 fmu_model.c -lm
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model_data.h"

typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char *fmi2String;
typedef char fmi2Byte;
#define fmi2True 1
#define fmi2False 0

typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef enum { fmi2DoStepStatus, fmi2PendingStatus, fmi2LastSuccessfulTime, fmi2Terminated } fmi2StatusKind;
typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
typedef void *(*fmi2CallbackAllocateMemory)(size_t, size_t);
typedef void (*fmi2CallbackFreeMemory)(void *);
typedef void (*fmi2StepFinished)(fmi2ComponentEnvironment, fmi2Status);
typedef struct {
    const fmi2CallbackLogger logger;
    const fmi2CallbackAllocateMemory allocateMemory;
    const fmi2CallbackFreeMemory freeMemory;
    const fmi2StepFinished stepFinished;
    const fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;
typedef struct {
    fmi2Boolean newDiscreteStatesNeeded;
    fmi2Boolean terminateSimulation;
    fmi2Boolean nominalsOfContinuousStatesChanged;
    fmi2Boolean valuesOfContinuousStatesChanged;
    fmi2Boolean nextEventTimeDefined;
    fmi2Real nextEventTime;
} fmi2EventInfo;

#define EXPORT __attribute__((visibility("default")))
#define NY (NY_LIN + NP + NHARV)
#define VR_DER NX
#define VR_U (2 * NX)
#define VR_Y (2 * NX + NU)
#define VR_END (2 * NX + NU + NY)

typedef struct {
    fmi2CallbackLogger logger;
    fmi2ComponentEnvironment env;
    fmi2CallbackFreeMemory free_memory;
    char name[256];
    int logging;
    int dirty;
    double time;
    double x[NX];
    double u[NU];
    double dx[NX];
    double y[NY + 1];
    double y_s[NS + 1];
    double phi[NS + 1];
    double parts[N_PARTS + 1];
} Model;

static void say(Model *m, fmi2Status status, const char *category, const char *text) {
    if (m->logger && (m->logging || status >= fmi2Warning))
        m->logger(m->env, m->name, status, category, "%s", text);
}

/* One check-valve batch: flows [q, -q] (CheckValve's opening, flow and reverse conductance). */
static void valve_group(const double *y, long long g, double *parts) {
    const long long *I = LAW_INTS;
    const double *F = LAW_FLOATS;
    long long k = I[g + 1], pos = I[g + 2], par = I[g + 3], po = I[g + 4];
    for (long long i = 0; i < k; i++) {
        double pc = F[par + i], reg = F[par + k + i], orifice = F[par + 2 * k + i];
        double res = F[par + 3 * k + i], flow_coef = F[par + 4 * k + i];
        double reverse = F[par + 6 * k + i];
        double dp = y[I[pos + i]] - y[I[pos + k + i]];
        double x = dp - pc;
        double root = hypot(x, reg);
        double twice_ramp = x + root;
        double q = orifice == 0.0 ? twice_ramp * (0.5 / res) : sqrt(twice_ramp) * flow_coef;
        q = q + reverse * dp;
        parts[po + i] = q;
        parts[po + k + i] = -q;
    }
}

/* One gas-accumulator batch: q = dV/dt = (p - p_g)/R_v on the flow and on the state. */
static void gas_group(const double *y, long long g, double *parts) {
    const long long *I = LAW_INTS;
    const double *F = LAW_FLOATS;
    long long k = I[g + 1], pos = I[g + 2], par = I[g + 3], po = I[g + 4];
    for (long long i = 0; i < k; i++) {
        double p_bar = F[par + i], v_gas = F[par + k + i], v_pre = F[par + 2 * k + i];
        double gamma = F[par + 3 * k + i], res = F[par + 4 * k + i];
        double gas = v_pre - y[I[pos + k + i]];
        double pg = p_bar * pow(v_gas / gas, gamma);
        double q = (y[I[pos + i]] - pg) / res;
        parts[po + i] = q;
        parts[po + k + i] = q;
    }
}

/* w ln(1 + e^(x/w)) (hiirs.laws.kernels_orifice._ramp). */
static double ramp(double x, double width) {
    double z = x / width;
    return width * (fmax(z, 0.0) + log1p(exp(-fabs(z))));
}

/* One orifice batch: flows [q, -q] (hiirs.laws.kernels_orifice.orifice_point): the
 * regularised square-root law, gated between its cracking and full-open pressures. */
static void orifice_group(const double *y, long long g, double *parts) {
    const long long *I = LAW_INTS;
    const double *F = LAW_FLOATS;
    long long k = I[g + 1], pos = I[g + 2], par = I[g + 3], po = I[g + 4];
    for (long long i = 0; i < k; i++) {
        double gated = F[par + i], pc = F[par + k + i], pf = F[par + 2 * k + i], width = F[par + 3 * k + i];
        double gain = F[par + 4 * k + i], pt = F[par + 5 * k + i], leak = F[par + 6 * k + i];
        double dp = y[I[pos + i]] - y[I[pos + k + i]];
        double q = gain * dp / sqrt(sqrt(dp * dp + pt * pt));
        if (gated != 0.0)
            q *= (ramp(dp - pc, width) - ramp(dp - pf, width)) / (pf - pc);
        q += leak * dp;
        parts[po + i] = q;
        parts[po + k + i] = -q;
    }
}

/* phi on S at y (|S|): the groups' terms, then the scatter matrix. */
static void laws_on_s(const double *y, double *parts, double *phi) {
    const long long *I = LAW_INTS;
    const double *F = LAW_FLOATS;
    long long n_groups = I[0], s = I[1], n_parts = I[2], scatter = I[4];
    for (long long j = 0; j < n_groups; j++) {
        long long g = 8 * (1 + j);
        if (I[g] == KIND_VALVE)
            valve_group(y, g, parts);
        else if (I[g] == KIND_GAS)
            gas_group(y, g, parts);
        else
            orifice_group(y, g, parts);
    }
    for (long long i = 0; i < s; i++) {
        double acc = 0.0;
        for (long long j = 0; j < n_parts; j++)
            acc += F[scatter + i * n_parts + j] * parts[j];
        phi[i] = acc;
    }
}

static double csr_row(const int *ptr, const int *idx, const double *val, int row, const double *v) {
    double acc = 0.0;
    for (int j = ptr[row]; j < ptr[row + 1]; j++)
        acc += val[j] * v[idx[j]];
    return acc;
}

/* The derivatives and the outputs at the present state and input. */
static void evaluate(Model *m) {
    if (!m->dirty)
        return;
    for (int i = 0; i < NX; i++)
        m->dx[i] = csr_row(A_PTR, A_IDX, A_VAL, i, m->x) + csr_row(B_PTR, B_IDX, B_VAL, i, m->u);
    if (NS > 0) {
        for (int i = 0; i < NS; i++)
            m->y_s[i] = m->x[S_IDX[i]];
        laws_on_s(m->y_s, m->parts, m->phi);
        for (int i = 0; i < NS; i++)
            m->dx[S_IDX[i]] += m->phi[i];
    }
    for (int i = 0; i < NX; i++)
        m->dx[i] += C0[i];
    for (int i = 0; i < NY_LIN; i++)
        m->y[i] = csr_row(YC_PTR, YC_IDX, YC_VAL, i, m->x) + csr_row(YD_PTR, YD_IDX, YD_VAL, i, m->u) + Y_E[i];
    double total = 0.0;
    for (int i = 0; i < NP; i++) {
        double w = m->y[POW_OF[i]];
        m->y[NY_LIN + i] = POW_GAIN[i] * w * w;
        total += m->y[NY_LIN + i];
    }
    if (NHARV)
        m->y[NY_LIN + NP] = total;
    m->dirty = 0;
}

EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
EXPORT const char *fmi2GetVersion(void) { return "2.0"; }

EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    (void)n;
    (void)cats;
    ((Model *)c)->logging = on;
    return fmi2OK;
}

EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String location,
                                     const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    (void)location;
    (void)visible;
    if (!cb || !cb->logger)
        return NULL;
    if (type != fmi2ModelExchange || !guid || strcmp(guid, MODEL_GUID) != 0) {
        cb->logger(cb->componentEnvironment, name, fmi2Error, "logError",
                   "this FMU is Model Exchange only, GUID %s", MODEL_GUID);
        return NULL;
    }
    Model *m = cb->allocateMemory ? cb->allocateMemory(1, sizeof(Model)) : calloc(1, sizeof(Model));
    if (!m)
        return NULL;
    memset(m, 0, sizeof(Model));
    m->logger = cb->logger;
    m->env = cb->componentEnvironment;
    m->free_memory = cb->allocateMemory ? cb->freeMemory : free;
    snprintf(m->name, sizeof m->name, "%s", name ? name : MODEL_IDENTIFIER);
    m->logging = logging;
    memcpy(m->x, START, sizeof(double) * NX);
    m->dirty = 1;
    return m;
}

EXPORT void fmi2FreeInstance(fmi2Component c) {
    Model *m = c;
    if (m && m->free_memory)
        m->free_memory(m);
}

EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tol_defined, fmi2Real tol, fmi2Real start,
                                      fmi2Boolean stop_defined, fmi2Real stop) {
    (void)tol_defined;
    (void)tol;
    (void)stop_defined;
    (void)stop;
    ((Model *)c)->time = start;
    return fmi2OK;
}

EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }

EXPORT fmi2Status fmi2Reset(fmi2Component c) {
    Model *m = c;
    memcpy(m->x, START, sizeof(double) * NX);
    memset(m->u, 0, sizeof(double) * NU);
    m->time = 0.0;
    m->dirty = 1;
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real value[]) {
    Model *m = c;
    for (size_t i = 0; i < n; i++) {
        unsigned int r = vr[i];
        if (r < NX) {
            value[i] = m->x[r];
            continue;
        }
        if (r >= VR_END) {
            say(m, fmi2Error, "logStatusError", "fmi2GetReal: unknown value reference");
            return fmi2Error;
        }
        evaluate(m);
        value[i] = r < VR_U ? m->dx[r - VR_DER] : r < VR_Y ? m->u[r - VR_U] : m->y[r - VR_Y];
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real value[]) {
    Model *m = c;
    for (size_t i = 0; i < n; i++) {
        unsigned int r = vr[i];
        if (r < NX)
            m->x[r] = value[i];
        else if (r >= VR_U && r < VR_Y)
            m->u[r - VR_U] = value[i];
        else {
            say(m, fmi2Error, "logStatusError", "fmi2SetReal: only states (start) and inputs can be set");
            return fmi2Error;
        }
    }
    m->dirty = 1;
    return fmi2OK;
}

static fmi2Status no_such(fmi2Component c, size_t n, const char *what) {
    if (n == 0)
        return fmi2OK;
    say(c, fmi2Error, "logStatusError", what);
    return fmi2Error;
}

EXPORT fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    (void)vr; (void)v; return no_such(c, n, "the model has no Integer variable");
}
EXPORT fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    (void)vr; (void)v; return no_such(c, n, "the model has no Boolean variable");
}
EXPORT fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    (void)vr; (void)v; return no_such(c, n, "the model has no String variable");
}
EXPORT fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    (void)vr; (void)v; return no_such(c, n, "the model has no Integer variable");
}
EXPORT fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    (void)vr; (void)v; return no_such(c, n, "the model has no Boolean variable");
}
EXPORT fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    (void)vr; (void)v; return no_such(c, n, "the model has no String variable");
}

static fmi2Status unsupported(fmi2Component c, const char *what) {
    say(c, fmi2Error, "logStatusError", what);
    return fmi2Error;
}

EXPORT fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) {
    (void)s; return unsupported(c, "fmi2GetFMUstate: not supported");
}
EXPORT fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) {
    (void)s; return unsupported(c, "fmi2SetFMUstate: not supported");
}
EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) {
    (void)s; return unsupported(c, "fmi2FreeFMUstate: not supported");
}
EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n) {
    (void)s; (void)n; return unsupported(c, "fmi2SerializedFMUstateSize: not supported");
}
EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) {
    (void)s; (void)b; (void)n; return unsupported(c, "fmi2SerializeFMUstate: not supported");
}
EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s) {
    (void)s; (void)b; (void)n; return unsupported(c, "fmi2DeSerializeFMUstate: not supported");
}
EXPORT fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                               const fmi2ValueReference z[], size_t nz, const fmi2Real dv[],
                                               fmi2Real dz[]) {
    (void)u; (void)nu; (void)z; (void)nz; (void)dv; (void)dz;
    return unsupported(c, "fmi2GetDirectionalDerivative: not supported");
}

EXPORT fmi2Status fmi2EnterEventMode(fmi2Component c) { (void)c; return fmi2OK; }

EXPORT fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info) {
    (void)c;
    info->newDiscreteStatesNeeded = fmi2False;
    info->terminateSimulation = fmi2False;
    info->nominalsOfContinuousStatesChanged = fmi2False;
    info->valuesOfContinuousStatesChanged = fmi2False;
    info->nextEventTimeDefined = fmi2False;
    info->nextEventTime = 0.0;
    return fmi2OK;
}

EXPORT fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) { (void)c; return fmi2OK; }

/* A bounded state (an accumulator's gas volume) outside its open interval ends the run. */
EXPORT fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean no_set_prior, fmi2Boolean *enter_event,
                                              fmi2Boolean *terminate) {
    Model *m = c;
    (void)no_set_prior;
    *enter_event = fmi2False;
    *terminate = fmi2False;
    for (int i = 0; i < NLIM; i++) {
        double v = m->x[LIM_IDX[i]];
        if (!(v > LIM_LO[i] && v < LIM_HI[i])) {
            char text[320];
            snprintf(text, sizeof text, "%s = %g left its range (%g, %g) at t = %g s: the accumulator %s",
                     LIM_NAME[i], v, LIM_LO[i], LIM_HI[i], m->time, v <= LIM_LO[i] ? "emptied" : "bottomed");
            say(m, fmi2Error, "logStatusError", text);
            *terminate = fmi2True;
        }
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetTime(fmi2Component c, fmi2Real t) {
    ((Model *)c)->time = t;
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t n) {
    Model *m = c;
    if (n != NX)
        return unsupported(c, "fmi2SetContinuousStates: wrong number of states");
    memcpy(m->x, x, sizeof(double) * NX);
    m->dirty = 1;
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real dx[], size_t n) {
    Model *m = c;
    if (n != NX)
        return unsupported(c, "fmi2GetDerivatives: wrong number of states");
    evaluate(m);
    memcpy(dx, m->dx, sizeof(double) * NX);
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real z[], size_t n) {
    (void)z;
    return n == 0 ? fmi2OK : unsupported(c, "fmi2GetEventIndicators: the model has none");
}

EXPORT fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t n) {
    if (n != NX)
        return unsupported(c, "fmi2GetContinuousStates: wrong number of states");
    memcpy(x, ((Model *)c)->x, sizeof(double) * NX);
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x[], size_t n) {
    if (n != NX)
        return unsupported(c, "fmi2GetNominalsOfContinuousStates: wrong number of states");
    memcpy(x, NOMINAL, sizeof(double) * NX);
    return fmi2OK;
}
