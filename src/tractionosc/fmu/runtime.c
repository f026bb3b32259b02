/* tractionosc FMU runtime: the FMI 2.0 Model Exchange and Co-Simulation interface around one generated model.
 *
 * Included at the end of the generated model source, which defines before it:
 *   NX, NP, NY, NE, EXACT              states, parameters, real outputs, model events, stick-slip switching
 *   VR_DER, VR_OUT, VR_PAR             first value reference of derivatives, outputs, parameters (states: 0)
 *   X_START[], X_NOMINAL[], P_START[]  start values and state magnitudes
 *   E_DIR[]                            model event directions (+1 rising, -1 falling, 0 both)
 *   model_rhs(mode, dir, t, x, p, dx)  the right-hand side: mode 0 smooth or slipping in direction dir, 1 stuck
 *   model_outputs(mode, dir, t, x, p, y)
 *   model_events(t, x, p, e)           the model's terminal events (zero crossings end the run)
 *   and, where EXACT: model_w, model_freq, model_static, model_kinetic0, model_dw  (see engine.py)
 *
 * The exact stick-slip switch is the engine's (tractionosc/simulate/engine.py), as FMI state events:
 *   slipping: indicator w*dir; when it reaches 0, stick if |F_req| <= R1, else slip the other way;
 *   stuck:    indicators R1 - F_req and R1 + F_req; when one reaches 0, slip the way the kinetic force drives.
 * Right after a switch into slip, w*dir is 0 to rounding: the indicator is held at 1 until an accepted step
 * shows w*dir > 0 ("armed"), so the event is not found again at the point it was handled.
 *
 * Co-Simulation integrates with an embedded Dormand-Prince 5(4) (relative tolerance: the experiment's, else
 * 1e-10; absolute 1e-3 of that times the state's nominal), locating events on the accepted step by bisection to 1e-13 s.
 * No Python, no library but libm.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"

#define NZ_SWITCH (EXACT ? 2 : 0)
#define NZ (NZ_SWITCH + NE)
#define ARR(n) ((n) > 0 ? (n) : 1)

typedef enum { PH_INSTANTIATED, PH_INIT, PH_EVENT, PH_CONTINUOUS, PH_STEP, PH_TERMINATED, PH_ERROR } Phase;

typedef struct {
    double time;
    double x[ARR(NX)];
    double p[ARR(NP)];
    double zprev[ARR(NZ)];  /* indicators at the last accepted point (Co-Simulation's crossing test) */
    double zevent[ARR(NZ)]; /* indicators when events were last handled (the direction of a model event) */
    int mode;      /* 0: smooth / slipping, 1: stuck */
    double dir;    /* slip direction, +1 or -1 */
    int armed;     /* slipping: the w*dir indicator is live */
    int terminated;
    double rtol, last_successful;
    fmi2Type type;
    Phase phase;
    fmi2Boolean logging;
    fmi2CallbackFunctions cb;
    char name[128];
} Instance;

static void logmsg(Instance *m, fmi2Status status, const char *category, const char *text) {
    if (m->cb.logger && (m->logging || status >= fmi2Error))
        m->cb.logger(m->cb.componentEnvironment, m->name, status, category, "%s", text);
}

/* ---- the model's modes -------------------------------------------------------------------------------- */
static void derivatives(Instance *m, double t, const double *x, double *dx) {
    model_rhs(m->mode, m->dir, t, x, m->p, dx);
}

static void indicators(Instance *m, double t, const double *x, double *z) {
#if NZ > 0
#if EXACT
    if (m->mode == 1) {
        double f = model_freq(t, x, m->p), r1 = model_static(t, x, m->p);
        z[0] = r1 - f;
        z[1] = r1 + f;
    } else {
        z[0] = m->armed ? model_w(t, x, m->p) * m->dir : 1.0;
        z[1] = 1.0;
    }
#endif
#if NE > 0
    model_events(t, x, m->p, z + NZ_SWITCH);
#endif
#else
    (void)m; (void)t; (void)x; (void)z;
#endif
}

#if EXACT
/* the direction d = +-1 for which the kinetic force d f(0) makes w move the way d says (engine.py) */
static double slip_direction(Instance *m, double t, const double *x, double f_req) {
    double f0 = model_kinetic0(t, x, m->p);
    double first = f_req >= 0 ? 1.0 : -1.0;
    double d;
    int k;
    for (k = 0; k < 2; k++) {
        d = k == 0 ? first : -first;
        if ((model_dw(t, x, m->p, d * f0) >= 0 ? 1.0 : -1.0) == d) return d;
    }
    return first;
}

static void initial_mode(Instance *m) {
    double w = model_w(m->time, m->x, m->p), f;
    m->armed = 0;
    if (fabs(w) > 1e-12) { m->mode = 0; m->dir = w > 0 ? 1.0 : -1.0; m->armed = 1; return; }
    f = model_freq(m->time, m->x, m->p);
    if (fabs(f) < model_static(m->time, m->x, m->p) * (1.0 - 1e-12)) { m->mode = 1; m->dir = 0.0; return; }
    m->mode = 0;
    m->dir = slip_direction(m, m->time, m->x, f);
}
#endif

/* handle the events at the current point: the stick-slip switch, terminal model events; returns 1 if the
 * mode changed */
static int handle_events(Instance *m) {
    int changed = 0;
#if NZ > 0
    double z[ARR(NZ)];
    int k;
    indicators(m, m->time, m->x, z);
#if NE > 0
    for (k = 0; k < NE; k++) {
        double before = m->zevent[NZ_SWITCH + k], now = z[NZ_SWITCH + k];
        int crossed = (E_DIR[k] <= 0 && before > 0 && now <= 0) || (E_DIR[k] >= 0 && before < 0 && now >= 0);
        if (crossed) m->terminated = 1;
    }
#endif
#if EXACT
    if (!m->terminated) {
        double f = model_freq(m->time, m->x, m->p);
        if (m->mode == 0 && m->armed && z[0] <= 0) {
            if (fabs(f) <= model_static(m->time, m->x, m->p)) { m->mode = 1; m->dir = 0.0; }
            else { m->dir = slip_direction(m, m->time, m->x, f); m->armed = 0; }
            changed = 1;
        } else if (m->mode == 1 && (z[0] <= 0 || z[1] <= 0)) {
            m->dir = slip_direction(m, m->time, m->x, f);
            m->mode = 0;
            m->armed = 0;
            changed = 1;
        }
    }
#endif
    indicators(m, m->time, m->x, z);
    for (k = 0; k < NZ; k++) m->zprev[k] = m->zevent[k] = z[k];
#else
    (void)m;
#endif
    return changed;
}

static void arm(Instance *m) {
#if EXACT
    if (m->mode == 0 && !m->armed && model_w(m->time, m->x, m->p) * m->dir > 0) m->armed = 1;
#endif
#if NZ > 0
    indicators(m, m->time, m->x, m->zprev);
#else
    (void)m;
#endif
}

/* ---- Co-Simulation: Dormand-Prince 5(4) with event location ------------------------------------------ */
static const double A21 = 1.0 / 5, A31 = 3.0 / 40, A32 = 9.0 / 40, A41 = 44.0 / 45, A42 = -56.0 / 15, A43 = 32.0 / 9,
    A51 = 19372.0 / 6561, A52 = -25360.0 / 2187, A53 = 64448.0 / 6561, A54 = -212.0 / 729, A61 = 9017.0 / 3168,
    A62 = -355.0 / 33, A63 = 46732.0 / 5247, A64 = 49.0 / 176, A65 = -5103.0 / 18656, B1 = 35.0 / 384,
    B3 = 500.0 / 1113, B4 = 125.0 / 192, B5 = -2187.0 / 6784, B6 = 11.0 / 84, E1 = 71.0 / 57600,
    E3 = -71.0 / 16695, E4 = 71.0 / 1920, E5 = -17253.0 / 339200, E6 = 22.0 / 525, E7 = -1.0 / 40;

typedef struct { double k[7][ARR(NX)]; } Stages;

/* one step of size h from (t, x) with st->k[0] = f(t, x) given: the 5th-order result in xn (and st->k[6] =
 * f(t + h, xn)), its error norm returned */
static double dopri_step(Instance *m, double t, const double *x, double h, double *xn, Stages *st) {
    double y[ARR(NX)], err = 0.0, (*k)[ARR(NX)] = st->k;
    int i;
    for (i = 0; i < NX; i++) y[i] = x[i] + h * A21 * k[0][i];
    derivatives(m, t + h / 5, y, k[1]);
    for (i = 0; i < NX; i++) y[i] = x[i] + h * (A31 * k[0][i] + A32 * k[1][i]);
    derivatives(m, t + 3 * h / 10, y, k[2]);
    for (i = 0; i < NX; i++) y[i] = x[i] + h * (A41 * k[0][i] + A42 * k[1][i] + A43 * k[2][i]);
    derivatives(m, t + 4 * h / 5, y, k[3]);
    for (i = 0; i < NX; i++) y[i] = x[i] + h * (A51 * k[0][i] + A52 * k[1][i] + A53 * k[2][i] + A54 * k[3][i]);
    derivatives(m, t + 8 * h / 9, y, k[4]);
    for (i = 0; i < NX; i++)
        y[i] = x[i] + h * (A61 * k[0][i] + A62 * k[1][i] + A63 * k[2][i] + A64 * k[3][i] + A65 * k[4][i]);
    derivatives(m, t + h, y, k[5]);
    for (i = 0; i < NX; i++)
        xn[i] = x[i] + h * (B1 * k[0][i] + B3 * k[2][i] + B4 * k[3][i] + B5 * k[4][i] + B6 * k[5][i]);
    derivatives(m, t + h, xn, k[6]);
    for (i = 0; i < NX; i++) {
        double e = h * (E1 * k[0][i] + E3 * k[2][i] + E4 * k[3][i] + E5 * k[4][i] + E6 * k[5][i] + E7 * k[6][i]);
        double sc = m->rtol * 1e-3 * X_NOMINAL[i] + m->rtol * fmax(fabs(x[i]), fabs(xn[i]));
        err += (e / sc) * (e / sc);
    }
    return NX > 0 ? sqrt(err / NX) : 0.0;
}

/* the step's continuous extension (Hairer, Norsett & Wanner, order 4) at t + theta h */
static void dense(const double *x, const double *xn, const Stages *st, double h, double theta, double *out) {
    static const double D1 = -12715105075.0 / 11282082432.0, D3 = 87487479700.0 / 32700410799.0,
        D4 = -10690763975.0 / 1880347072.0, D5 = 701980252875.0 / 199316789632.0,
        D6 = -1453857185.0 / 822651844.0, D7 = 69997945.0 / 29380423.0;
    int i;
    for (i = 0; i < NX; i++) {
        double r2 = xn[i] - x[i], r3 = h * st->k[0][i] - r2, r4 = r2 - h * st->k[6][i] - r3;
        double r5 = h * (D1 * st->k[0][i] + D3 * st->k[2][i] + D4 * st->k[3][i] + D5 * st->k[4][i] + D6 * st->k[5][i] +
                         D7 * st->k[6][i]);
        out[i] = x[i] + theta * (r2 + (1 - theta) * (r3 + theta * (r4 + (1 - theta) * r5)));
    }
}

static int crossed(const double *before, const double *after) {
    int k;
    for (k = 0; k < NZ; k++)
        if ((before[k] > 0 && after[k] <= 0) || (before[k] < 0 && after[k] >= 0)) return 1;
    return 0;
}

/* where the step size underflows on the way to a terminal event at a singular point of the right-hand side
 * (the braking models' wheel lock at standstill: the slip divides by V2), the event is taken as reached once its
 * indicator is 1e-9 of its value at the last event: returns 1 and ends the run */
static int at_terminal_event(Instance *m) {
#if NE > 0
    double z[ARR(NZ)];
    int k;
    indicators(m, m->time, m->x, z);
    for (k = 0; k < NE; k++) {
        if (fabs(z[NZ_SWITCH + k]) <= 1e-9 * fabs(m->zevent[NZ_SWITCH + k])) {
            m->terminated = 1;
            logmsg(m, fmi2OK, "logEvents", "terminal event reached where the step size underflows");
            return 1;
        }
    }
#else
    (void)m;
#endif
    return 0;
}

/* integrate from m->time to t_end; returns 0, or -1 when the step size underflows or too many steps. Events
 * are found as the engine finds them: on each accepted step, located by bisection on its continuous extension */
static int integrate(Instance *m, double t_end) {
    Stages st;
    double xn[ARR(NX)], zn[ARR(NZ)];
    double h = fmin(t_end - m->time, 1e-3);
    long steps = 0;
    while (m->time < t_end && !m->terminated) {
        double err, t = m->time;
        int i;
        if (++steps > 100000000L) { logmsg(m, fmi2Error, "logStatusError", "more than 1e8 steps in one DoStep"); return -1; }
        if (t + h > t_end || t_end - (t + h) < 1e-12 * fmax(1.0, fabs(t_end))) h = t_end - t;
        derivatives(m, t, m->x, st.k[0]);
        err = dopri_step(m, t, m->x, h, xn, &st);
        if (!(err <= 1.0)) {
            h *= isfinite(err) ? fmax(0.2, 0.9 * pow(err, -0.2)) : 0.1;
            if (h < 1e-14 * fmax(1.0, fabs(t))) {
                char text[96];
                if (at_terminal_event(m)) return 0;
                snprintf(text, sizeof text, "step size underflow at t = %.9g s", t);
                logmsg(m, fmi2Error, "logStatusError", text);
                return -1;
            }
            continue;
        }
        indicators(m, t + h, xn, zn);
        if (NZ > 0 && crossed(m->zprev, zn)) {
            double lo = 0.0, hi = 1.0, xs[ARR(NX)], zs[ARR(NZ)];
            int it;
            for (it = 0; it < 200 && (hi - lo) * h > 1e-13 * fmax(1.0, fabs(t)); it++) {
                double mid = 0.5 * (lo + hi);
                dense(m->x, xn, &st, h, mid, xs);
                indicators(m, t + mid * h, xs, zs);
                if (crossed(m->zprev, zs)) hi = mid; else lo = mid;
            }
            if (hi < 1.0) dense(m->x, xn, &st, h, hi, xs);
            else for (i = 0; i < NX; i++) xs[i] = xn[i];
            for (i = 0; i < NX; i++) m->x[i] = xs[i];
            m->time = hi < 1.0 ? t + hi * h : t + h;
            handle_events(m);
            continue;
        }
        for (i = 0; i < NX; i++) m->x[i] = xn[i];
        m->time = t + h;
        arm(m);
        h *= fmin(5.0, fmax(0.2, 0.9 * pow(fmax(err, 1e-10), -0.2)));
    }
    return 0;
}

/* ---- FMI 2.0 --------------------------------------------------------------------------------------- */
#define INST ((Instance *)c)
#define CHECK(cond, msg) do { if (!(cond)) { logmsg(INST, fmi2Error, "logStatusError", msg); return fmi2Error; } } while (0)

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    (void)n; (void)cats;
    INST->logging = on;
    return fmi2OK;
}

static void reset(Instance *m) {
    int i;
    m->time = 0.0;
    for (i = 0; i < NX; i++) m->x[i] = X_START[i];
    for (i = 0; i < NP; i++) m->p[i] = P_START[i];
    m->mode = 0; m->dir = 1.0; m->armed = 1; m->terminated = 0;
    m->rtol = 1e-10; m->last_successful = 0.0;
    m->phase = PH_INSTANTIATED;
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String location,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    Instance *m;
    (void)location; (void)visible;
    if (!guid || strcmp(guid, MODEL_GUID) != 0) {
        if (cb && cb->logger) cb->logger(cb->componentEnvironment, name, fmi2Error, "logStatusError",
                                         "wrong GUID %s, expected %s", guid ? guid : "(null)", MODEL_GUID);
        return NULL;
    }
    m = (Instance *)calloc(1, sizeof(Instance));
    if (!m) return NULL;
    if (cb) m->cb = *cb;
    snprintf(m->name, sizeof m->name, "%s", name ? name : "tractionosc");
    m->type = type;
    m->logging = logging;
    reset(m);
    return m;
}

void fmi2FreeInstance(fmi2Component c) { free(c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDefined, fmi2Real tol, fmi2Real start,
                               fmi2Boolean stopDefined, fmi2Real stop) {
    (void)stopDefined; (void)stop;
    if (tolDefined && tol > 0) INST->rtol = tol;
    INST->time = start;
    INST->last_successful = start;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) { INST->phase = PH_INIT; return fmi2OK; }

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Instance *m = INST;
#if EXACT
    initial_mode(m);
#endif
    arm(m);
#if NZ > 0
    memcpy(m->zevent, m->zprev, sizeof m->zevent);
#endif
    m->phase = m->type == fmi2ModelExchange ? PH_EVENT : PH_STEP;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c) { INST->phase = PH_TERMINATED; return fmi2OK; }
fmi2Status fmi2Reset(fmi2Component c) { reset(INST); return fmi2OK; }

static void outputs(Instance *m, double *y) { model_outputs(m->mode, m->dir, m->time, m->x, m->p, y); }

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real value[]) {
    Instance *m = INST;
    double dx[ARR(NX)], y[ARR(NY)];
    size_t i;
    derivatives(m, m->time, m->x, dx);
    outputs(m, y);
    for (i = 0; i < n; i++) {
        unsigned r = vr[i];
        if (r < NX) value[i] = m->x[r];
        else if (r >= VR_DER && r < VR_DER + NX) value[i] = dx[r - VR_DER];
        else if (r >= VR_OUT && r < VR_OUT + NY) value[i] = y[r - VR_OUT];
        else if (r >= VR_PAR && r < VR_PAR + NP) value[i] = m->p[r - VR_PAR];
        else CHECK(0, "fmi2GetReal: unknown value reference");
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real value[]) {
    Instance *m = INST;
    size_t i;
    for (i = 0; i < n; i++) {
        unsigned r = vr[i];
        if (r < NX) { CHECK(m->phase == PH_INSTANTIATED || m->phase == PH_INIT, "fmi2SetReal: a state is set only before initialisation"); m->x[r] = value[i]; }
        else if (r >= VR_PAR && r < VR_PAR + NP) m->p[r - VR_PAR] = value[i];
        else CHECK(0, "fmi2SetReal: not a state start value or parameter");
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer value[]) {
    size_t i;
    for (i = 0; i < n; i++) {
        CHECK(EXACT && vr[i] == 0, "fmi2GetInteger: unknown value reference");
        value[i] = INST->mode == 1;
    }
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer value[]) {
    (void)vr; (void)value;
    CHECK(n == 0, "fmi2SetInteger: no integer is settable");
    return fmi2OK;
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean value[]) {
    (void)vr; (void)value;
    CHECK(n == 0, "fmi2GetBoolean: the model has no Boolean variable");
    return fmi2OK;
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean value[]) {
    (void)vr; (void)value;
    CHECK(n == 0, "fmi2SetBoolean: the model has no Boolean variable");
    return fmi2OK;
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String value[]) {
    (void)vr; (void)value;
    CHECK(n == 0, "fmi2GetString: the model has no String variable");
    return fmi2OK;
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String value[]) {
    (void)vr; (void)value;
    CHECK(n == 0, "fmi2SetString: the model has no String variable");
    return fmi2OK;
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *state) {
    Instance *copy = *state ? (Instance *)*state : (Instance *)malloc(sizeof(Instance));
    CHECK(copy != NULL, "fmi2GetFMUstate: out of memory");
    *copy = *INST;
    *state = copy;
    return fmi2OK;
}
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state) {
    fmi2CallbackFunctions cb = INST->cb;
    CHECK(state != NULL, "fmi2SetFMUstate: no state");
    *INST = *(Instance *)state;
    INST->cb = cb;
    return fmi2OK;
}
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *state) {
    (void)c;
    free(*state);
    *state = NULL;
    return fmi2OK;
}
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state, size_t *size) {
    (void)c; (void)state;
    *size = sizeof(Instance);
    return fmi2OK;
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate state, fmi2Byte bytes[], size_t size) {
    CHECK(size >= sizeof(Instance), "fmi2SerializeFMUstate: buffer too small");
    memcpy(bytes, state, sizeof(Instance));
    return fmi2OK;
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte bytes[], size_t size, fmi2FMUstate *state) {
    CHECK(size == sizeof(Instance), "fmi2DeSerializeFMUstate: wrong size");
    if (!*state) *state = malloc(sizeof(Instance));
    CHECK(*state != NULL, "fmi2DeSerializeFMUstate: out of memory");
    memcpy(*state, bytes, sizeof(Instance));
    return fmi2OK;
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                        const fmi2ValueReference z[], size_t nz, const fmi2Real dv[], fmi2Real dz[]) {
    (void)u; (void)nu; (void)z; (void)nz; (void)dv; (void)dz;
    CHECK(0, "fmi2GetDirectionalDerivative: not provided (providesDirectionalDerivative=false)");
    return fmi2Error;
}

/* ---- Model Exchange ---- */
fmi2Status fmi2EnterEventMode(fmi2Component c) { INST->phase = PH_EVENT; return fmi2OK; }

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info) {
    Instance *m = INST;
    handle_events(m);
    info->newDiscreteStatesNeeded = fmi2False;
    info->terminateSimulation = m->terminated ? fmi2True : fmi2False;
    info->nominalsOfContinuousStatesChanged = fmi2False;
    info->valuesOfContinuousStatesChanged = fmi2False;
    info->nextEventTimeDefined = fmi2False;
    info->nextEventTime = 0.0;
    return fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) { INST->phase = PH_CONTINUOUS; return fmi2OK; }

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation) {
    (void)noSetFMUStatePriorToCurrentPoint;
    arm(INST);
    *enterEventMode = fmi2False;
    *terminateSimulation = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real t) { INST->time = t; return fmi2OK; }

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
    size_t i;
    CHECK(nx == NX, "fmi2SetContinuousStates: wrong number of states");
    for (i = 0; i < nx; i++) INST->x[i] = x[i];
    return fmi2OK;
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real dx[], size_t nx) {
    double d[ARR(NX)];
    size_t i;
    CHECK(nx == NX, "fmi2GetDerivatives: wrong number of states");
    derivatives(INST, INST->time, INST->x, d);
    for (i = 0; i < nx; i++) dx[i] = d[i];
    return fmi2OK;
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real z[], size_t nz) {
    double zz[ARR(NZ)];
    size_t i;
    CHECK(nz == NZ, "fmi2GetEventIndicators: wrong number of indicators");
    indicators(INST, INST->time, INST->x, zz);
    for (i = 0; i < nz; i++) z[i] = zz[i];
    return fmi2OK;
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    size_t i;
    CHECK(nx == NX, "fmi2GetContinuousStates: wrong number of states");
    for (i = 0; i < nx; i++) x[i] = INST->x[i];
    return fmi2OK;
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real nominal[], size_t nx) {
    size_t i;
    (void)c;
    for (i = 0; i < nx; i++) nominal[i] = X_NOMINAL[i];
    return fmi2OK;
}

/* ---- Co-Simulation ---- */
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    (void)vr; (void)order; (void)value;
    CHECK(n == 0, "fmi2SetRealInputDerivatives: the model has no inputs");
    return fmi2OK;
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                        const fmi2Integer order[], fmi2Real value[]) {
    (void)vr; (void)order; (void)value;
    CHECK(n == 0, "fmi2GetRealOutputDerivatives: not provided (maxOutputDerivativeOrder=0)");
    return fmi2OK;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    Instance *m = INST;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (m->terminated) return fmi2Discard;
    if (fabs(t - m->time) > 1e-9 * fmax(1.0, fabs(t))) {
        logmsg(m, fmi2Error, "logStatusError", "fmi2DoStep: the communication point is not the FMU's time");
        return fmi2Error;
    }
    if (integrate(m, t + h) != 0) return fmi2Error;
    m->last_successful = m->time;
    if (m->terminated) return fmi2Discard;
    m->time = t + h;
    return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component c) { (void)c; return fmi2Error; }
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) {
    (void)c; (void)s;
    *value = fmi2OK;
    return fmi2OK;
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {
    CHECK(s == fmi2LastSuccessfulTime, "fmi2GetRealStatus: only fmi2LastSuccessfulTime");
    *value = INST->last_successful;
    return fmi2OK;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value) {
    (void)s; (void)value;
    CHECK(0, "fmi2GetIntegerStatus: no integer status");
    return fmi2Error;
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value) {
    CHECK(s == fmi2Terminated, "fmi2GetBooleanStatus: only fmi2Terminated");
    *value = INST->terminated ? fmi2True : fmi2False;
    return fmi2OK;
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value) {
    (void)s; (void)value;
    CHECK(0, "fmi2GetStringStatus: no string status");
    return fmi2Error;
}
