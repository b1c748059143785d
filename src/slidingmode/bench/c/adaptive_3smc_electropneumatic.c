/* Loop (c) in plain C: adaptive 3SMC (8.5)-(8.12), (8.38) on the electropneumatic
 * actuator (9.1)-(9.3) (ISO 6358 valve flows, end-of-stroke stops), RD3 scheme
 * (9.15)-(9.19) with the equivalent control, benchmark reference (9.5); m fixed
 * RK4 steps of dt per sample Te under the zero-order hold; every sample records
 * the signals simulate() records. Each block reads the parameter vector of its
 * slidingmode block and computes in the order of its compiled core.
 *
 * usage: adaptive_3smc_electropneumatic n_samples m_sub Te dt
 *            NP pp... NE ep... NS sp... NR rp... NC cp... p_P p_N v y repeats
 * (the estimator is the pass-through: NE = 1 and its one ignored value)
 * prints: best_cpu_seconds p_P p_N v y last_u
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "bench_common.h"

#define REC 26 /* t, x 4, y 4, z 4, s 2, u, w, r 4, info 5 */
#define PI 3.141592653589793

static double spow(double x, double p) {
    if (x > 0.0) return pow(x, p);
    if (x < 0.0) return -pow(-x, p);
    return 0.0;
}

/* plants/electropneumatic.py parameter layout */
enum { MASS, AREA, HALF_VOLUME, GAS_CONSTANT, TEMPERATURE, POLYTROPIC, FRICTION,
       F_AMPLITUDE, F_FREQUENCY, F_PHASE, STROKE, FULL_STATE, FLOW };
/* plants/pneumatic_flow.py */
enum { P_SUPPLY, P_EXHAUST, CONDUCTANCE, CRITICAL_RATIO, W_MAX, LEAKAGE, FLOW_TEMPERATURE };
#define RHO_0 1.185
#define T_0 293.15
#define LAMINAR_RATIO 0.999

static double iso6358_phi(double r, double b) {
    if (r <= b) return 1.0;
    if (r <= LAMINAR_RATIO) {
        double x = (r - b) / (1.0 - b);
        return sqrt(1.0 - x * x);
    }
    double x = (LAMINAR_RATIO - b) / (1.0 - b);
    return (1.0 - r) / (1.0 - LAMINAR_RATIO) * sqrt(1.0 - x * x);
}

static double mass_flow(double p_up, double p_down, double C, double b, double T) {
    if (p_up >= p_down) return C * p_up * RHO_0 * sqrt(T_0 / T) * iso6358_phi(p_down / p_up, b);
    return -C * p_down * RHO_0 * sqrt(T_0 / T) * iso6358_phi(p_up / p_down, b);
}

static double flow_alpha(double p, const double *fp) {
    double C_l = fp[LEAKAGE] * fp[CONDUCTANCE], b = fp[CRITICAL_RATIO], T = fp[FLOW_TEMPERATURE];
    return mass_flow(fp[P_SUPPLY], p, C_l, b, T) - mass_flow(p, fp[P_EXHAUST], C_l, b, T);
}

static double flow_beta(double p, double side, const double *fp) {
    double C_w = fp[CONDUCTANCE] / fp[W_MAX], b = fp[CRITICAL_RATIO], T = fp[FLOW_TEMPERATURE];
    if (side > 0.0) return mass_flow(fp[P_SUPPLY], p, C_w, b, T);
    return mass_flow(p, fp[P_EXHAUST], C_w, b, T);
}

static double chamber_mass_flow(double p, double w, const double *fp) {
    double w_max = fp[W_MAX];
    double m = w_max <= w ? w_max : w;
    double wc = -w_max >= m ? -w_max : m;
    return flow_alpha(p, fp) + flow_beta(p, wc, fp) * wc;
}

static double external_force(double t, const double *p) {
    return p[F_AMPLITUDE] * sin(2.0 * PI * p[F_FREQUENCY] * t + p[F_PHASE]);
}

static double external_force_rate(double t, const double *p) {
    double omega = 2.0 * PI * p[F_FREQUENCY];
    return p[F_AMPLITUDE] * omega * cos(omega * t + p[F_PHASE]);
}

static double stop_acceleration(double q, double q_dot, double q_ddot, double lo, double hi) {
    if ((q >= hi && q_dot >= 0.0 && q_ddot > 0.0) || (q <= lo && q_dot <= 0.0 && q_ddot < 0.0))
        return 0.0;
    return q_ddot;
}

static void rhs(double t, const double *x, double w, const double *p, double *dx) {
    double p_P = x[0], p_N = x[1], v = x[2], y = x[3];
    double S = p[AREA], rT = p[GAS_CONSTANT] * p[TEMPERATURE], k = p[POLYTROPIC];
    double V_P = p[HALF_VOLUME] + S * y, V_N = p[HALF_VOLUME] - S * y;
    double q_P = chamber_mass_flow(p_P, w, p + FLOW), q_N = chamber_mass_flow(p_N, -w, p + FLOW);
    double force = S * (p_P - p_N) - p[FRICTION] * v - external_force(t, p);
    double dv = stop_acceleration(y, v, force / p[MASS], -p[STROKE], p[STROKE]);
    dx[0] = k * rT / V_P * (q_P - S * p_P * v / rT);
    dx[1] = k * rT / V_N * (q_N + S * p_N * v / rT);
    dx[2] = dv;
    dx[3] = v;
}

static void stop_projection(double *x, const double *p) {
    double hi = p[STROKE], lo = -p[STROKE];
    if (x[3] >= hi) {
        x[3] = hi;
        x[2] = x[2] <= 0.0 ? x[2] : 0.0;
    } else if (x[3] <= lo) {
        x[3] = lo;
        x[2] = x[2] >= 0.0 ? x[2] : 0.0;
    }
}

/* applications/electropneumatic_benchmark.py (9.5) */
static void reference(double t, const double *p, double *r) {
    double A = p[0], omega;
    if (t <= p[3]) omega = p[1];
    else if (t < p[4]) { r[0] = r[1] = r[2] = r[3] = 0.0; return; }
    else omega = p[2];
    double c = cos(omega * t), s = sin(omega * t);
    r[0] = A * c;
    r[1] = -A * omega * s;
    r[2] = -A * omega * omega * c;
    r[3] = A * omega * omega * omega * s;
}

/* applications/electropneumatic.py: scheme header, then the nominal plant */
enum { LAMBDA, ORDER, I_PP, I_PN, I_V, I_Y, I_A, PHI_MIN, NOMINAL };

static double nominal_acceleration(double t, double p_P, double p_N, double v, const double *p) {
    return (p[AREA] * (p_P - p_N) - p[FRICTION] * v - external_force(t, p)) / p[MASS];
}

static void sliding(const double *z, const double *r, const double *sp, double *s) {
    /* order 3 with sigma and sigma' only */
    s[0] = z[(int)sp[I_Y]] - r[0];
    s[1] = z[(int)sp[I_V]] - r[1];
}

static double equivalent_control(double t, const double *z, const double *r, double u,
                                 const double *sp) {
    const double *p = sp + NOMINAL, *fl = p + FLOW;
    double p_P = z[(int)sp[I_PP]], p_N = z[(int)sp[I_PN]], v = z[(int)sp[I_V]];
    double y = z[(int)sp[I_Y]], lam = sp[LAMBDA];
    double M = p[MASS], S = p[AREA], k = p[POLYTROPIC], b_v = p[FRICTION];
    double krTS_M = k * p[GAS_CONSTANT] * p[TEMPERATURE] * S / M;
    double V_P = p[HALF_VOLUME] + S * y, V_N = p[HALF_VOLUME] - S * y;
    double psi = (krTS_M * (flow_alpha(p_P, fl) / V_P - flow_alpha(p_N, fl) / V_N)
                  - k * S * S / M * (p_P / V_P + p_N / V_N) * v
                  + (M * lam - b_v) / M * nominal_acceleration(t, p_P, p_N, v, p)
                  - external_force_rate(t, p) / M - r[3] - lam * r[2]);
    double phi_plus = krTS_M * (flow_beta(p_P, 1.0, fl) / V_P + flow_beta(p_N, -1.0, fl) / V_N);
    double phi_minus = krTS_M * (flow_beta(p_P, -1.0, fl) / V_P + flow_beta(p_N, 1.0, fl) / V_N);
    double demand = u - psi;
    double phi = demand >= 0.0 ? phi_plus : phi_minus;
    return demand / (phi >= sp[PHI_MIN] ? phi : sp[PHI_MIN]);
}

/* controllers/third_order.py with switching_gain.py's 2SMOFC step */
enum { PREV_SIGN, SINCE, PLANNED, INTERVAL, STARTED, GAIN, LAYER };
static double third_order(const double *s, const double *p, double *st, double *info) {
    double K_m = st[GAIN];
    if (st[STARTED] == 1.0) {
        double step = st[LAYER] == 1.0 ? p[6] * p[4] : -p[6] * p[4];
        double K = K_m + step;
        K_m = K >= p[5] ? K : p[5];
        st[GAIN] = K_m;
    }
    double z1 = s[0];
    int in_first = fabs(z1) > p[3] * K_m * (p[4] * p[4] * p[4]);
    double sigma_bar = in_first ? s[1] + p[2] * spow(z1, 2.0 / 3.0) : s[1];
    double sg = sign(sigma_bar);
    int changed = st[STARTED] == 1.0 && sg != st[PREV_SIGN];
    if (st[STARTED] == 1.0) st[SINCE] += 1.0;
    if (changed) {
        st[INTERVAL] = st[SINCE];
        st[SINCE] = 0.0;
    }
    st[PREV_SIGN] = sg;
    st[STARTED] = 1.0;
    if (changed) st[PLANNED] = 1.0;
    int large = st[SINCE] < st[PLANNED];
    double K = large ? p[1] * K_m : K_m;
    st[LAYER] = in_first ? 1.0 : 2.0;
    info[0] = K; info[1] = large; info[2] = st[LAYER]; info[3] = sigma_bar; info[4] = K_m;
    return -K * sign(sigma_bar);
}

int main(int argc, char **argv) {
    if (argc < 15) {
        fprintf(stderr, "usage: %s n_samples m_sub Te dt NP pp... NE ep... NS sp... NR rp... "
                        "NC cp... p_P p_N v y repeats\n", argv[0]);
        return 2;
    }
    long n_samples = atol(argv[1]), m_sub = atol(argv[2]);
    double Te = atof(argv[3]), dt = atof(argv[4]);
    int at = 5, npp, nep, nsp, nrp, ncp;
    const double *pp = take(argv, &at, &npp), *ep = take(argv, &at, &nep);
    const double *sp = take(argv, &at, &nsp), *rp = take(argv, &at, &nrp);
    const double *cp = take(argv, &at, &ncp);
    double x0[4];
    for (int i = 0; i < 4; i++) x0[i] = atof(argv[at++]);
    int repeats = atoi(argv[at++]);
    double best = 1e300, x[4], last_u = 0.0, *rec;
    for (int rep = 0; rep < repeats; rep++) {
        double t0 = cpu_seconds();
        rec = malloc(sizeof(double) * REC * (size_t)n_samples);
        double cst[7] = {0.0, 0.0, 0.0, 0.0, 0.0, cp[0], 2.0}, y[4], r[4], s[2], info[5];
        for (int i = 0; i < 4; i++) x[i] = x0[i];
        for (long k = 0; k < n_samples; k++) {
            double t = k * Te;
            y[0] = x[3]; y[1] = x[2]; y[2] = x[0]; y[3] = x[1]; /* full-state sensors; z = y */
            reference(t, rp, r);
            sliding(y, r, sp, s);
            double u = third_order(s, cp, cst, info);
            double w = equivalent_control(t, y, r, u, sp);
            double *row = rec + REC * k;
            row[0] = t;
            for (int i = 0; i < 4; i++) { row[1 + i] = x[i]; row[5 + i] = y[i]; row[9 + i] = y[i]; }
            row[13] = s[0]; row[14] = s[1]; row[15] = u; row[16] = w;
            for (int i = 0; i < 4; i++) row[17 + i] = r[i];
            for (int i = 0; i < 5; i++) row[21 + i] = info[i];
            for (long j = 0; j < m_sub; j++) {
                double tj = t + j * dt, k1[4], k2[4], k3[4], k4[4], xt[4];
                rhs(tj, x, w, pp, k1);
                for (int i = 0; i < 4; i++) xt[i] = x[i] + 0.5 * dt * k1[i];
                rhs(tj + 0.5 * dt, xt, w, pp, k2);
                for (int i = 0; i < 4; i++) xt[i] = x[i] + 0.5 * dt * k2[i];
                rhs(tj + 0.5 * dt, xt, w, pp, k3);
                for (int i = 0; i < 4; i++) xt[i] = x[i] + dt * k3[i];
                rhs(tj + dt, xt, w, pp, k4);
                for (int i = 0; i < 4; i++)
                    x[i] = x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                stop_projection(x, pp);
                for (int i = 0; i < 4; i++) {
                    double v = fabs(x[i]);
                    if (!(v < INFINITY)) { fprintf(stderr, "diverged\n"); return 1; }
                }
            }
        }
        last_u = rec[REC * (n_samples - 1) + 15];
        free(rec);
        double el = cpu_seconds() - t0;
        if (el < best) best = el;
    }
    (void)npp; (void)nep; (void)ep; (void)nsp; (void)ncp;
    printf("%.9e %.17g %.17g %.17g %.17g %.17g\n", best, x[0], x[1], x[2], x[3], last_u);
    return 0;
}
