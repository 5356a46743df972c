/* Line search of L-BFGS-B: the Moré–Thuente (1994) safeguarded cubic/quadratic
   search for a step satisfying the strong Wolfe conditions, written from the paper
   (MINPACK-2 dcsrch/dcstep logic: two stages, modified function psi(stp) =
   f(stp) - f(0) - ftol*stp*f'(0) in the first stage, interval update, bisection
   safeguard when the interval does not shrink by 0.66 in two steps).
   The caller evaluates f and f' at *stp whenever INFL__LS_EVALUATE is returned. */

enum {
    INFL__LS_EVALUATE = 0,   /* evaluate at the new stp and call again */
    INFL__LS_CONVERGED,      /* strong Wolfe conditions hold */
    INFL__LS_WARNING,        /* rounding errors / xtol / stpmax / stpmin: accept stp */
    INFL__LS_ERROR           /* bad input (stp outside [stpmin, stpmax] or ascent direction) */
};

typedef struct infl__ls {
    double ftol, gtol, xtol, stpmin, stpmax;
    int brackt, stage;
    double finit, ginit, gtest, width, width1;
    double stx, fx, gx, sty, fy, gy, stmin, stmax;
} infl__ls;

#define INFL__LS_XTRAPL 1.1
#define INFL__LS_XTRAPU 4.0

/* One safeguarded step (Moré–Thuente §4): given the interval end points (stx, fx, dx)
   (best so far) and (sty, fy, dy), and the trial (stp, fp, dp), compute a new trial step
   and update the interval. */
static void infl__ls_step(double *stx, double *fx, double *dx, double *sty, double *fy, double *dy,
                          double *stp, double fp, double dp, int *brackt, double stpmin, double stpmax) {
    double sgnd = dp * (*dx / fabs(*dx));
    double stpf, stpc, stpq, theta, s, gamma, p, q, r;
    if (fp > *fx) {
        /* case 1: higher function value; the minimum is bracketed. */
        theta = 3.0 * (*fx - fp) / (*stp - *stx) + *dx + dp;
        s = fmax(fabs(theta), fmax(fabs(*dx), fabs(dp)));
        gamma = s * sqrt((theta / s) * (theta / s) - (*dx / s) * (dp / s));
        if (*stp < *stx) gamma = -gamma;
        p = (gamma - *dx) + theta;
        q = ((gamma - *dx) + gamma) + dp;
        r = p / q;
        stpc = *stx + r * (*stp - *stx);
        stpq = *stx + ((*dx / ((*fx - fp) / (*stp - *stx) + *dx)) / 2.0) * (*stp - *stx);
        if (fabs(stpc - *stx) < fabs(stpq - *stx)) stpf = stpc;
        else stpf = stpc + (stpq - stpc) / 2.0;
        *brackt = 1;
    } else if (sgnd < 0.0) {
        /* case 2: lower value, derivatives of opposite sign; bracketed. */
        theta = 3.0 * (*fx - fp) / (*stp - *stx) + *dx + dp;
        s = fmax(fabs(theta), fmax(fabs(*dx), fabs(dp)));
        gamma = s * sqrt((theta / s) * (theta / s) - (*dx / s) * (dp / s));
        if (*stp > *stx) gamma = -gamma;
        p = (gamma - dp) + theta;
        q = ((gamma - dp) + gamma) + *dx;
        r = p / q;
        stpc = *stp + r * (*stx - *stp);
        stpq = *stp + (dp / (dp - *dx)) * (*stx - *stp);
        if (fabs(stpc - *stp) > fabs(stpq - *stp)) stpf = stpc;
        else stpf = stpq;
        *brackt = 1;
    } else if (fabs(dp) < fabs(*dx)) {
        /* case 3: lower value, same sign, derivative magnitude decreases. The cubic
           step is used only if it is in the right direction (tends to infinity otherwise). */
        theta = 3.0 * (*fx - fp) / (*stp - *stx) + *dx + dp;
        s = fmax(fabs(theta), fmax(fabs(*dx), fabs(dp)));
        gamma = s * sqrt(fmax(0.0, (theta / s) * (theta / s) - (*dx / s) * (dp / s)));
        if (*stp > *stx) gamma = -gamma;
        p = (gamma - dp) + theta;
        q = (gamma + (*dx - dp)) + gamma;
        r = p / q;
        if (r < 0.0 && gamma != 0.0) stpc = *stp + r * (*stx - *stp);
        else if (*stp > *stx) stpc = stpmax;
        else stpc = stpmin;
        stpq = *stp + (dp / (dp - *dx)) * (*stx - *stp);
        if (*brackt) {
            /* a minimizer has been bracketed: stay well inside the interval. */
            stpf = fabs(stpc - *stp) < fabs(stpq - *stp) ? stpc : stpq;
            if (*stp > *stx) stpf = fmin(*stp + 0.66 * (*sty - *stp), stpf);
            else stpf = fmax(*stp + 0.66 * (*sty - *stp), stpf);
        } else {
            stpf = fabs(stpc - *stp) > fabs(stpq - *stp) ? stpc : stpq;
            stpf = fmin(stpmax, stpf);
            stpf = fmax(stpmin, stpf);
        }
    } else {
        /* case 4: lower value, same sign, derivative does not decrease. */
        if (*brackt) {
            theta = 3.0 * (fp - *fy) / (*sty - *stp) + *dy + dp;
            s = fmax(fabs(theta), fmax(fabs(*dy), fabs(dp)));
            gamma = s * sqrt((theta / s) * (theta / s) - (*dy / s) * (dp / s));
            if (*stp > *sty) gamma = -gamma;
            p = (gamma - dp) + theta;
            q = ((gamma - dp) + gamma) + *dy;
            r = p / q;
            stpc = *stp + r * (*sty - *stp);
            stpf = stpc;
        } else if (*stp > *stx) {
            stpf = stpmax;
        } else {
            stpf = stpmin;
        }
    }
    /* update the interval that contains a minimizer */
    if (fp > *fx) {
        *sty = *stp; *fy = fp; *dy = dp;
    } else {
        if (sgnd < 0.0) { *sty = *stx; *fy = *fx; *dy = *dx; }
        *stx = *stp; *fx = fp; *dx = dp;
    }
    *stp = stpf;
}

/* Start a search at f(0) = f, f'(0) = g < 0 with the first trial *stp. */
static int infl__ls_start(infl__ls *ls, double f, double g, double stp) {
    if (stp < ls->stpmin || stp > ls->stpmax || g >= 0.0 || !(ls->ftol >= 0.0) || !(ls->gtol >= 0.0) ||
        !(ls->xtol >= 0.0) || ls->stpmin < 0.0 || ls->stpmax < ls->stpmin)
        return INFL__LS_ERROR;
    ls->brackt = 0;
    ls->stage = 1;
    ls->finit = f;
    ls->ginit = g;
    ls->gtest = ls->ftol * g;
    ls->width = ls->stpmax - ls->stpmin;
    ls->width1 = ls->width / 0.5;
    ls->stx = 0.0; ls->fx = f; ls->gx = g;
    ls->sty = 0.0; ls->fy = f; ls->gy = g;
    ls->stmin = 0.0;
    ls->stmax = stp + INFL__LS_XTRAPU * stp;
    return INFL__LS_EVALUATE;
}

/* The caller evaluated f and g = f'(stp) at *stp; returns what to do next and the
   next trial in *stp. */
static int infl__ls_next(infl__ls *ls, double f, double g, double *stp) {
    double ftest = ls->finit + *stp * ls->gtest;
    int warn = 0;
    if (ls->stage == 1 && f <= ftest && g >= 0.0) ls->stage = 2;
    if (ls->brackt && (*stp <= ls->stmin || *stp >= ls->stmax)) warn = 1;           /* rounding errors */
    if (ls->brackt && ls->stmax - ls->stmin <= ls->xtol * ls->stmax) warn = 1;      /* xtol test */
    if (*stp == ls->stpmax && f <= ftest && g <= ls->gtest) warn = 1;              /* stp = stpmax */
    if (*stp == ls->stpmin && (f > ftest || g >= ls->gtest)) warn = 1;             /* stp = stpmin */
    if (f <= ftest && fabs(g) <= ls->gtol * (-ls->ginit)) return INFL__LS_CONVERGED;
    if (warn) return INFL__LS_WARNING;
    if (ls->stage == 1 && f <= ls->fx && f > ftest) {
        /* first stage with a lower value but no sufficient decrease: step on the
           modified function psi, whose derivatives are shifted by gtest. */
        double fm = f - *stp * ls->gtest;
        double fxm = ls->fx - ls->stx * ls->gtest, fym = ls->fy - ls->sty * ls->gtest;
        double gm = g - ls->gtest, gxm = ls->gx - ls->gtest, gym = ls->gy - ls->gtest;
        infl__ls_step(&ls->stx, &fxm, &gxm, &ls->sty, &fym, &gym, stp, fm, gm, &ls->brackt, ls->stmin,
                      ls->stmax);
        ls->fx = fxm + ls->stx * ls->gtest;
        ls->fy = fym + ls->sty * ls->gtest;
        ls->gx = gxm + ls->gtest;
        ls->gy = gym + ls->gtest;
    } else {
        infl__ls_step(&ls->stx, &ls->fx, &ls->gx, &ls->sty, &ls->fy, &ls->gy, stp, f, g, &ls->brackt,
                      ls->stmin, ls->stmax);
    }
    if (ls->brackt) {
        /* bisect if the interval did not shrink enough in the last two steps */
        if (fabs(ls->sty - ls->stx) >= 0.66 * ls->width1) *stp = ls->stx + 0.5 * (ls->sty - ls->stx);
        ls->width1 = ls->width;
        ls->width = fabs(ls->sty - ls->stx);
        ls->stmin = fmin(ls->stx, ls->sty);
        ls->stmax = fmax(ls->stx, ls->sty);
    } else {
        ls->stmin = *stp + INFL__LS_XTRAPL * (*stp - ls->stx);
        ls->stmax = *stp + INFL__LS_XTRAPU * (*stp - ls->stx);
    }
    *stp = fmax(*stp, ls->stpmin);
    *stp = fmin(*stp, ls->stpmax);
    /* no progress possible: fall back to the best step */
    if ((ls->brackt && (*stp <= ls->stmin || *stp >= ls->stmax)) ||
        (ls->brackt && ls->stmax - ls->stmin <= ls->xtol * ls->stmax))
        *stp = ls->stx;
    return INFL__LS_EVALUATE;
}

/* The trial at *stp gave a non-finite f or gradient: the step is too long. Cap all
   further trials below it and move halfway back towards the best step stx. */
static void infl__ls_reject(infl__ls *ls, double *stp) {
    double bad = *stp;
    if (bad > ls->stx) {
        ls->stpmax = fmax(ls->stpmin, fmin(ls->stpmax, ls->stx + 0.5 * (bad - ls->stx)));
        if (ls->stmax > bad) ls->stmax = bad;
    }
    *stp = ls->stx + 0.5 * (bad - ls->stx);
}
