/* The reduction of one plane's friction rows and their Fourier-Motzkin
 * emission (docs/model.md §Half-planes), written once and compiled twice
 * by src/planes.c (not a header of its own: no include guard; nothing
 * else includes it): PR_WITH_A 1 for a plane with an interval box, whose
 * rows carry their weights a of the equations of motion, and PR_WITH_A 0
 * for the exact route, whose rows neither compute nor copy them (the
 * weights cost the exact route 5.5 % of its instructions and the
 * compiler's inlining of the reduction, docs/results.md §10.1). Both
 * copies do the same arithmetic on alpha, beta, gamma and h, in the same
 * order. PR(name) names this copy's functions; planes.c defines the
 * sink, emit() and the helpers used here before including it. */

/* One friction row A phi <= b reduced to
 * alpha sdd + beta sd^2 + gamma + lambda h <= 0 (docs/model.md §Half-planes);
 * with PR_WITH_A, a: the weights of the equations of motion in it,
 * alpha = a . U, beta = a . V, gamma = a . Q + constants (what a box on
 * U, V, Q moves it by: fsa_plane_bounds). */
typedef struct PR(row) {
    double alpha, beta, gamma, h;
#if PR_WITH_A
    double a[3];
#endif
} PR(row);

/* a p + b q, each of alpha, beta, gamma and h, with c taken off gamma:
 * friction rows from force coordinates. */
static inline PR(row) PR(combine)(const PR(row) *p, double a, const PR(row) *q, double b, double c)
{
    PR(row) r;
    r.alpha = a * p->alpha + b * q->alpha;
    r.beta = a * p->beta + b * q->beta;
    r.gamma = a * p->gamma + b * q->gamma - c;
    r.h = a * p->h + b * q->h;
#if PR_WITH_A
    r.a[0] = a * p->a[0] + b * q->a[0];
    r.a[1] = a * p->a[1] + b * q->a[1];
    r.a[2] = a * p->a[2] + b * q->a[2];
#endif
    return r;
}

/* sgn p - c: a force coordinate's row with a sign and a bound (a box side,
 * or no lift-off). */
static inline PR(row) PR(signed_row)(const PR(row) *p, double sgn, double c)
{
    PR(row) r;
    r.alpha = sgn * p->alpha;
    r.beta = sgn * p->beta;
    r.gamma = sgn * p->gamma - c;
    r.h = sgn * p->h;
#if PR_WITH_A
    r.a[0] = sgn * p->a[0];
    r.a[1] = sgn * p->a[1];
    r.a[2] = sgn * p->a[2];
#endif
    return r;
}

/* Each force coordinate phi_k reduced as a row: phi_k = alpha sdd +
 * beta x + gamma + lambda h, from one particular solution of E phi = U sdd
 * + V x + Q (alpha, beta, gamma) and the unit null vector (h).
 * The particular solution has phi_j = 0 for the column j of largest |v_j|,
 * whose complement S = (s1 s2 s3) has det S = (-1)^j v_j (already known,
 * and the best conditioned of the four); S^-1 has the rows s2 x s3,
 * s3 x s1, s1 x s2 over det S. Any particular solution serves: the
 * half-planes do not depend on which (the difference is a multiple of v,
 * absorbed by each row's lambda h term and cancelled by Fourier-Motzkin),
 * so no pseudo-inverse is needed. */
static void PR(reduce_coordinates)(const fsa_plane_problem *pp, const fsa_vec3 col[4],
                                   const double v[4], double inv_vn, PR(row) red[4])
{
    fsa_vec3 w[3], u, vv, q;
    int c[3], j = 0, k, n = 0;
    double inv_det;
    for (k = 1; k < 4; ++k) {
        j = fabs(v[k]) > fabs(v[j]) ? k : j;
    }
    for (k = 0; k < 4; ++k) {
        red[k].h = v[k] * inv_vn;
        if (k != j) {
            c[n++] = k;
        }
    }
    inv_det = (j % 2 ? -1.0 : 1.0) / v[j];
    w[0] = fsa_v3_cross(col[c[1]], col[c[2]]);
    w[1] = fsa_v3_cross(col[c[2]], col[c[0]]);
    w[2] = fsa_v3_cross(col[c[0]], col[c[1]]);
    /* E phi = U sdd + V x + Q (docs/model.md §Planes). */
    u = fsa_v3(pp->mass_kg * pp->t.a, pp->mass_kg * pp->t.b, pp->inertia_kgm2 * pp->w_s);
    vv = fsa_v3(pp->mass_kg * pp->k.a, pp->mass_kg * pp->k.b, pp->inertia_kgm2 * pp->w_ss);
    /* Less the load reserve's E phi_R, folded in by fsa_plane_build
     * (docs/model.md §Load reserve); x - 0 is x, so without a reserve this
     * is the arithmetic of Q alone, bit for bit. */
    q = fsa_v3_sub(fsa_v3(-pp->mass_kg * pp->g.a, -pp->mass_kg * pp->g.b, 0.0), pp->q_reserve);
    red[j].alpha = red[j].beta = red[j].gamma = 0.0;
#if PR_WITH_A
    red[j].a[0] = red[j].a[1] = red[j].a[2] = 0.0;
#endif
    for (k = 0; k < 3; ++k) {
#if PR_WITH_A
        red[c[k]].a[0] = w[k].x * inv_det;
        red[c[k]].a[1] = w[k].y * inv_det;
        red[c[k]].a[2] = w[k].z * inv_det;
#endif
        red[c[k]].alpha = fsa_v3_dot(w[k], u) * inv_det;
        red[c[k]].beta = fsa_v3_dot(w[k], vv) * inv_det;
        red[c[k]].gamma = fsa_v3_dot(w[k], q) * inv_det;
    }
}

/* Friction rows A phi <= b of the problem reduced (docs/model.md
 * §Half-planes): each row has one or two non-zeros, so it is a combination
 * of two reduced force coordinates, scaled to |A| = 1 so that values are
 * newtons. Cone: per contact the two edges, then (frictionless) the
 * no-lift-off row. */
static int PR(cone_rows)(const fsa_plane_problem *pp, const PR(row) red[4], PR(row) rows[MAX_ROWS])
{
    int i, n = 0;
    double inv_an = 0.0, mu_an = 0.0;
    for (i = 0; i < 2; ++i) {
        const fsa_plane_contact *c = &pp->contact[i];
        const PR(row) *p1 = &red[2 * i], *p2 = &red[2 * i + 1];
        /* 1 / |A| of a cone edge row, |A| = sqrt(1 + mu^2): one division
         * for both edges ((+-1) * inv_an is exact), and one per plane when
         * both contacts have the same mu (as the pitch and roll planes do). */
        if (i == 0 || c->mu2 != pp->contact[0].mu2) {
            inv_an = 1.0 / sqrt(1.0 + c->mu2 * c->mu2);
            mu_an = -c->mu2 * inv_an;
        }
        /* +-phi_t - mu phi_n <= 0: the two edges of the cone. */
        rows[n++] = PR(combine)(p2, -1.0 * inv_an, p1, mu_an, 0.0);
        rows[n++] = PR(combine)(p2, 1.0 * inv_an, p1, mu_an, 0.0);
        if (!(c->mu2 > 0.0)) {
            /* Without friction the edges only pin phi_t = 0: keep the
             * no-lift-off row phi_n >= 0 explicitly. */
            rows[n++] = PR(signed_row)(p1, -1.0, 0.0);
        }
    }
    return n;
}

/* Box: per contact and side, |phi_1| <= mu1 N and |phi_2| <= mu2 N (unit
 * rows already). */
static int PR(box_rows)(const fsa_plane_problem *pp, const PR(row) red[4], PR(row) rows[MAX_ROWS])
{
    int i, side, n = 0;
    for (i = 0; i < 2; ++i) {
        const fsa_plane_contact *c = &pp->contact[i];
        const PR(row) *p1 = &red[2 * i], *p2 = &red[2 * i + 1];
        for (side = 0; side < 2; ++side) {
            double sgn = side ? 1.0 : -1.0;
            rows[n++] = PR(signed_row)(p1, sgn, c->mu1 * c->load_n); /* |phi_1| <= mu1 N */
            rows[n++] = PR(signed_row)(p2, sgn, c->mu2 * c->load_n); /* |phi_2| <= mu2 N */
        }
    }
    return n;
}

/* Reduce every friction row to alpha sdd + beta x + gamma + lambda h <= 0,
 * each row of unit |A| and v of unit length so that values are newtons.
 * Returns the row count, or -1 if E is rank-deficient. */
static int PR(reduce_rows)(const fsa_plane_problem *pp, PR(row) rows[MAX_ROWS])
{
    fsa_vec3 col[4];
    double v[4], vn2;
    PR(row) red[4];
    build_e(pp, col);
    null_vector(col, v);
    vn2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3];
    if (!full_rank(col, vn2)) {
        return -1;
    }
    PR(reduce_coordinates)(pp, col, v, 1.0 / sqrt(vn2), red);
    return pp->friction == FSA_FRICTION_CONE ? PR(cone_rows)(pp, red, rows) : PR(box_rows)(pp, red, rows);
}

/* Emit a final row a sdd + b x + c <= 0 given by alpha, beta, gamma: as
 * it is on the exact route; with PR_WITH_A (w: its weights) its worst case
 * over the box |dV_i| <= dv_i, |dQ_i| <= dq_i (docs/results.md "Noisy
 * maps"): beta + sum |a_i| dv_i (x = sd^2 >= 0) and gamma + sum |a_i|
 * dq_i. E, and so v, h and the Fourier-Motzkin multipliers (-h_k,
 * h_j >= 0), do not depend on V and Q, so the rows of the box's worst
 * cases cut exactly the set of (sdd, sd^2) feasible for every V, Q in the
 * box: robust, not merely conservative. */
#if PR_WITH_A
static inline void PR(emit_row)(hp_sink *s, double alpha, double beta, double gamma,
                                const double w[3])
{
    const fsa_plane_bounds *b = s->bounds;
    emit(s, alpha, beta + fabs(w[0]) * b->dv[0] + fabs(w[1]) * b->dv[1] + fabs(w[2]) * b->dv[2],
         gamma + fabs(w[0]) * b->dq[0] + fabs(w[1]) * b->dq[1] + fabs(w[2]) * b->dq[2]);
}
#define PR_EMIT(s, alpha, beta, gamma, w) PR(emit_row)(s, alpha, beta, gamma, w)
#else
#define PR_EMIT(s, alpha, beta, gamma, w) emit(s, alpha, beta, gamma)
#endif

/* Emit the Fourier-Motzkin row (-h_k) p + h_j q of a pair (p with h_j > 0,
 * q with h_k < 0), which eliminates lambda: combine(p, -h_k, q, h_j, 0.0)
 * term for term (x - 0.0 is x), without its lambda term, never read. */
static inline void PR(emit_pair)(hp_sink *s, const PR(row) *p, const PR(row) *q)
{
    double a = -q->h, b = p->h;
    double alpha = a * p->alpha + b * q->alpha, beta = a * p->beta + b * q->beta;
    double gamma = a * p->gamma + b * q->gamma;
#if PR_WITH_A
    double w[3];
    w[0] = a * p->a[0] + b * q->a[0];
    w[1] = a * p->a[1] + b * q->a[1];
    w[2] = a * p->a[2] + b * q->a[2];
#endif
    PR_EMIT(s, alpha, beta, gamma, w);
}

/* Reduce the problem and emit its half-planes (Fourier-Motzkin) to s. */
static fsa_status PR(emit_halfplanes)(const fsa_plane_problem *pp, hp_sink *s)
{
    PR(row) rows[MAX_ROWS];
    int neg[MAX_ROWS], sign[MAX_ROWS], n, n_neg = 0, j, k;
    n = PR(reduce_rows)(pp, rows);
    if (n < 0) {
        return FSA_E_DEGENERATE;
    }
    s->force_scale = pp->mass_kg * FSA_G0;
    /* The rows with h < 0, in order: the partners of each h > 0 row. */
    for (j = 0; j < n; ++j) {
        sign[j] = h_sign(rows[j].h);
        if (sign[j] < 0) {
            neg[n_neg++] = j;
        }
    }
    for (j = 0; j < n; ++j) {
        const PR(row) *rj = &rows[j];
        if (sign[j] == 0) {
            PR_EMIT(s, rj->alpha, rj->beta, rj->gamma, rj->a);
        }
        for (k = 0; sign[j] > 0 && k < n_neg; ++k) {
            /* Fourier-Motzkin: (-h_k) row_j + h_j row_k <= 0 eliminates lambda. */
            PR(emit_pair)(s, rj, &rows[neg[k]]);
        }
    }
    flush(s);
    return s->full ? FSA_E_CAPACITY : FSA_OK;
}

#undef PR_EMIT
