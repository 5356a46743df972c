/* linalg — approximate minimum degree ordering (Amestoy, Davis & Duff, SIMAX
   17(4) 1996; TOMS 30(3) 2004): quotient graph of variables and elements,
   approximate external degrees from |Le \ Lk|, element absorption and
   aggressive absorption, mass elimination, supervariables found by hashing,
   dense rows (degree > max(16, 10 sqrt n)) ordered last, and a final postorder of
   the assembly tree. Storage: iw holds every object's list (elements first for
   a variable), pe[i] its start, len[i] its length; a flipped pe (-x-2) names
   the object i was absorbed into. */
#include "sparse.h"
#include <math.h>
#include <string.h>

#define INFL__AMD_FLIP(i) (-(i)-2)


typedef struct infl__amd {
    int32_t n;
    int64_t nzmax, cnz;
    int32_t *iw;
    int64_t *pe, *w;
    int32_t *len, *nv, *next, *last, *head, *elen, *degree, *hhead;
} infl__amd;

/* Garbage collection in place: the first entry of every live object's list
   (pe >= 0, len > 0) is replaced by the flipped object id and saved in pe; a scan
   then slides each list down. Grows iw when the compacted lists plus need do not fit. */
static int infl__amd_compact(infl_ctx *ctx, infl__amd *a, int64_t need) {
    int32_t j, *iw = a->iw;
    int64_t p, q = 0;
    for (j = 0; j < a->n; j++) {
        if (a->pe[j] < 0) continue;
        if (a->len[j] == 0) {
            a->pe[j] = 0; /* no entries: any position */
            continue;
        }
        p = a->pe[j];
        a->pe[j] = iw[p];
        iw[p] = INFL__AMD_FLIP(j);
    }
    for (p = 0; p < a->cnz;) {
        if (iw[p] < 0) {
            int32_t k, l;
            j = INFL__AMD_FLIP(iw[p]);
            l = a->len[j];
            iw[q] = (int32_t)a->pe[j];
            a->pe[j] = q;
            q++;
            p++;
            for (k = 1; k < l; k++) iw[q++] = iw[p++];
        } else p++;
    }
    a->cnz = q;
    if (q + need >= a->nzmax) {
        int64_t nz = (q + need) * 3 / 2 + a->n + 16;
        int32_t *n2 = (int32_t *)infl__realloc(ctx, a->iw, sizeof(int32_t) * (size_t)nz);
        if (!n2) return 0;
        a->iw = n2;
        a->nzmax = nz;
    }
    return 1;
}

/* Depth-first postorder of the assembly tree (head/next child lists). */
static int32_t infl__amd_tdfs(int32_t root, int32_t k, int32_t *head, const int32_t *next, int32_t *post,
                              int32_t *stack) {
    int32_t top = 0;
    stack[0] = root;
    while (top >= 0) {
        int32_t p = stack[top], c = head[p];
        if (c == -1) {
            top--;
            post[k++] = p;
        } else {
            head[p] = next[c];
            stack[++top] = c;
        }
    }
    return k;
}

infl_status infl__order_amd(infl_ctx *ctx, const infl__graph *g, int32_t *perm) {
    int32_t count = 0;
    return infl__order_amd_ex(ctx, g, NULL, NULL, perm, &count);
}

infl_status infl__order_amd_ex(infl_ctx *ctx, const infl__graph *g, const int32_t *weight, const char *halo,
                               int32_t *perm, int32_t *count) {
    infl__amd A;
    int32_t n = g->n, i, j, k, d, dense, mindeg = 0, nel = 0, W = 0, halo_w = 0;
    int64_t p, mark, lemax = 0, nnz = g->xadj[n];
    infl_status st = INFL_OK;
    memset(&A, 0, sizeof A);
    *count = 0;
    if (n == 0) return INFL_OK;
    for (i = 0; i < n; i++) {
        int32_t wi = weight ? weight[i] : 1;
        W += wi;
        if (halo && halo[i]) halo_w += wi;
    }
    A.n = n;
#ifdef INFL__AMD_TIGHT
    A.nzmax = nnz + 16; /* testing: garbage collection very often */
#else
    A.nzmax = nnz + nnz / 5 + 2 * (int64_t)n + 16;
#endif
    A.iw = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)A.nzmax);
    A.pe = INFL__NEW(ctx, int64_t, (size_t)n + 1);
    A.w = INFL__NEW(ctx, int64_t, (size_t)n + 1);
    A.len = INFL__NEW(ctx, int32_t, (size_t)n + 1);
    A.nv = INFL__NEW(ctx, int32_t, (size_t)n + 1);
    A.next = INFL__NEW(ctx, int32_t, (size_t)n + 1);
    A.last = INFL__NEW(ctx, int32_t, (size_t)n + 1);
    A.head = INFL__NEW(ctx, int32_t, (size_t)W + 1);
    A.elen = INFL__NEW(ctx, int32_t, (size_t)n + 1);
    A.degree = INFL__NEW(ctx, int32_t, (size_t)n + 1);
    A.hhead = INFL__NEW(ctx, int32_t, (size_t)n + 1);
    if (!A.iw || !A.pe || !A.w || !A.len || !A.nv || !A.next || !A.last || !A.head || !A.elen ||
        !A.degree || !A.hhead) { st = infl__no_memory(ctx, "AMD ordering"); goto done; }
    {
        int32_t *iw = A.iw, *len = A.len, *nv = A.nv, *next = A.next, *last = A.last, *head = A.head;
        int32_t *elen = A.elen, *degree = A.degree, *hhead = A.hhead;
        int64_t *pe = A.pe, *w = A.w;
        int32_t nvn = 0; /* weight of the dense rows, ordered last */
        memcpy(iw, g->adj, sizeof(int32_t) * (size_t)nnz);
        A.cnz = nnz;
        dense = (int32_t)fmax(16.0, 10.0 * sqrt((double)W));
        if (dense > W - 2) dense = W - 2;
        for (i = 0; i <= W; i++) head[i] = -1;
        for (i = 0; i < n; i++) {
            pe[i] = g->xadj[i];
            len[i] = (int32_t)(g->xadj[i + 1] - g->xadj[i]);
            nv[i] = weight ? weight[i] : 1;
            next[i] = last[i] = hhead[i] = -1;
            w[i] = 1;
            elen[i] = 0;
        }
        for (i = 0; i < n; i++) {
            int64_t q, dsum = 0;
            for (q = g->xadj[i]; q < g->xadj[i + 1]; q++) dsum += nv[g->adj[q]];
            degree[i] = (int32_t)dsum;
        }
        mark = 2;
        for (i = 0; i < n; i++) {
            d = degree[i];
            if (halo && halo[i]) continue; /* constrained: never a pivot */
            if (d == 0) { /* isolated: an element at once */
                elen[i] = -2;
                nel += nv[i];
                pe[i] = -1;
                w[i] = 0;
            } else if (d > dense && dense >= 0) { /* dense: absorbed into the dummy root n */
                nel += nv[i];
                nvn += nv[i];
                nv[i] = 0;
                elen[i] = -1;
                pe[i] = INFL__AMD_FLIP((int64_t)n);
            } else {
                if (head[d] != -1) last[head[d]] = i;
                next[i] = head[d];
                head[d] = i;
            }
        }
        while (nel < W - halo_w) {
            int32_t elenk, nvk, dk = 0, k1, k2, e;
            int64_t pk1, pk2, pk, pj, ln;
            for (k = -1; mindeg < W && (k = head[mindeg]) == -1; mindeg++) {}
            if (k < 0) break; /* cannot happen for a consistent graph */
            if (next[k] != -1) last[next[k]] = -1;
            head[mindeg] = next[k];
            elenk = elen[k];
            nvk = nv[k];
            nel += nvk;
            if (elenk > 0 && A.cnz + mindeg >= A.nzmax) {
                if (!infl__amd_compact(ctx, &A, (int64_t)mindeg + n)) { st = infl__no_memory(ctx, "AMD ordering"); goto done; }
                iw = A.iw;
            }
            /* construct the new element Lk from k's elements and variables */
            nv[k] = -nvk;
            p = pe[k];
            pk1 = (elenk == 0) ? p : A.cnz;
            pk2 = pk1;
            for (k1 = 1; k1 <= elenk + 1; k1++) {
                if (k1 > elenk) {
                    e = k;
                    pj = p;
                    ln = len[k] - elenk;
                } else {
                    e = iw[p++];
                    pj = pe[e];
                    ln = len[e];
                }
                for (k2 = 1; k2 <= ln; k2++) {
                    int32_t nvi;
                    i = iw[pj++];
                    if ((nvi = nv[i]) <= 0) continue;
                    dk += nvi;
                    nv[i] = -nvi;
                    iw[pk2++] = i;
                    if (halo && halo[i]) continue; /* not in a degree list */
                    if (next[i] != -1) last[next[i]] = last[i];
                    if (last[i] != -1) next[last[i]] = next[i];
                    else head[degree[i]] = next[i];
                }
                if (e != k) {
                    pe[e] = INFL__AMD_FLIP((int64_t)k);
                    w[e] = 0;
                }
            }
            if (elenk != 0) A.cnz = pk2;
            degree[k] = dk;
            pe[k] = pk1;
            len[k] = (int32_t)(pk2 - pk1);
            elen[k] = -2;
            /* |Le \ Lk| for every element e adjacent to Lk: w[e] - mark */
            for (pk = pk1; pk < pk2; pk++) {
                int32_t eln, nvi;
                int64_t wnvi;
                i = iw[pk];
                if ((eln = elen[i]) <= 0) continue;
                nvi = -nv[i];
                wnvi = mark - nvi;
                for (p = pe[i]; p <= pe[i] + eln - 1; p++) {
                    e = iw[p];
                    if (w[e] >= mark) w[e] -= nvi;
                    else if (w[e] != 0) w[e] = degree[e] + wnvi;
                }
            }
            /* approximate degrees, element absorption, hash of each variable */
            for (pk = pk1; pk < pk2; pk++) {
                int64_t p1, p2, p3, p4, pn;
                uint64_t h = 0;
                int64_t dd = 0;
                i = iw[pk];
                p1 = pe[i];
                p2 = p1 + elen[i] - 1;
                pn = p1;
                for (p = p1; p <= p2; p++) {
                    e = iw[p];
                    if (w[e] != 0) {
                        int64_t dext = w[e] - mark;
                        if (dext > 0) {
                            dd += dext;
                            iw[pn++] = e;
                            h += (uint64_t)e;
                        } else { /* aggressive absorption: Le is inside Lk */
                            pe[e] = INFL__AMD_FLIP((int64_t)k);
                            w[e] = 0;
                        }
                    }
                }
                elen[i] = (int32_t)(pn - p1 + 1);
                p3 = pn;
                p4 = p1 + len[i];
                for (p = p2 + 1; p < p4; p++) {
                    int32_t nvj;
                    j = iw[p];
                    if ((nvj = nv[j]) <= 0) continue;
                    dd += nvj;
                    iw[pn++] = j;
                    h += (uint64_t)j;
                }
                if (dd == 0 && !(halo && halo[i])) { /* mass elimination: i is indistinguishable from k */
                    int32_t nvi = -nv[i];
                    pe[i] = INFL__AMD_FLIP((int64_t)k);
                    dk -= nvi;
                    nvk += nvi;
                    nel += nvi;
                    nv[i] = 0;
                    elen[i] = -1;
                } else {
                    if (dd < degree[i]) degree[i] = (int32_t)dd;
                    iw[pn] = iw[p3];
                    iw[p3] = iw[p1];
                    iw[p1] = k;
                    len[i] = (int32_t)(pn - p1 + 1);
                    h %= (uint64_t)n;
                    next[i] = hhead[h];
                    hhead[h] = i;
                    last[i] = (int32_t)h;
                }
            }
            degree[k] = dk;
            if (dk > lemax) lemax = dk;
            mark += lemax + 1;
            /* supervariables: compare the variables of each hash bucket */
            for (pk = pk1; pk < pk2; pk++) {
                int32_t h;
                i = iw[pk];
                if (nv[i] >= 0) continue;
                h = last[i];
                i = hhead[h];
                hhead[h] = -1;
                for (; i != -1 && next[i] != -1; i = next[i], mark++) {
                    int32_t lni = len[i], eln = elen[i], jlast = i;
                    for (p = pe[i] + 1; p <= pe[i] + lni - 1; p++) w[iw[p]] = mark;
                    for (j = next[i]; j != -1;) {
                        int ok = (len[j] == lni) && (elen[j] == eln) && (!halo || halo[i] == halo[j]);
                        for (p = pe[j] + 1; ok && p <= pe[j] + lni - 1; p++)
                            if (w[iw[p]] != mark) ok = 0;
                        if (ok) {
                            pe[j] = INFL__AMD_FLIP((int64_t)i);
                            nv[i] += nv[j];
                            nv[j] = 0;
                            elen[j] = -1;
                            j = next[j];
                            next[jlast] = j;
                        } else {
                            jlast = j;
                            j = next[j];
                        }
                    }
                }
            }
            /* finalize Lk and put its variables back in the degree lists */
            for (p = pk1, pk = pk1; pk < pk2; pk++) {
                int32_t nvi;
                i = iw[pk];
                if ((nvi = -nv[i]) <= 0) continue;
                nv[i] = nvi;
                d = degree[i] + dk - nvi;
                if (d > W - nel - nvi) d = W - nel - nvi;
                if (d < 0) d = 0;
                if (halo && halo[i]) {
                    next[i] = last[i] = -1;
                    degree[i] = d;
                    iw[p++] = i;
                    continue;
                }
                if (head[d] != -1) last[head[d]] = i;
                next[i] = head[d];
                last[i] = -1;
                head[d] = i;
                if (d < mindeg) mindeg = d;
                degree[i] = d;
                iw[p++] = i;
            }
            nv[k] = nvk;
            if ((len[k] = (int32_t)(p - pk1)) == 0) {
                pe[k] = -1;
                w[k] = 0;
            }
            if (elenk != 0) A.cnz = p;

        }
        /* assembly tree: parent of each object, then a postorder */
        {
            int32_t *parent = A.degree, *chead = A.head, *cnext = A.next, *stack = A.last;
            int32_t *order = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * ((size_t)n + 1));
            int32_t cnt = 0;
            if (!order) {
                st = infl__no_memory(ctx, "AMD ordering");
                goto done;
            }
            for (i = 0; i < n; i++) {
                int64_t q = pe[i];
                parent[i] = q < -1 ? (int32_t)INFL__AMD_FLIP(q) : -1;
            }
            for (i = 0; i <= n; i++) chead[i] = -1;
            /* child lists: element children first, then the nonprincipal variables
               (nv = 0) that were absorbed into the node, so that these come right
               before their principal variable in the postorder */
            for (j = n - 1; j >= 0; j--) {
                int32_t pp = parent[j];
                if (pp < 0 || nv[j] != 0) continue;
                cnext[j] = chead[pp];
                chead[pp] = j;
            }
            for (j = n - 1; j >= 0; j--) {
                int32_t pp = parent[j];
                if (pp < 0 || nv[j] == 0) continue;
                cnext[j] = chead[pp];
                chead[pp] = j;
            }
            for (i = 0; i < n; i++)
                if (parent[i] < 0) cnt = infl__amd_tdfs(i, cnt, chead, cnext, order, stack);
            if (nvn > 0) cnt = infl__amd_tdfs(n, cnt, chead, cnext, order, stack);
            /* drop the dummy root; everything else is in the order */
            k = 0;
            for (i = 0; i < cnt; i++)
                if (order[i] != n && !(halo && halo[order[i]])) perm[k++] = order[i];
            *count = k;
            if (!halo && k != n) st = infl__error(ctx, INFL_ERR_INTERNAL, "AMD ordering: %d of %d vertices ordered", (int)k, (int)n);
            infl__free(ctx, order);
        }
    }
done:
    infl__free(ctx, A.iw);
    infl__free(ctx, A.pe);
    infl__free(ctx, A.w);
    infl__free(ctx, A.len);
    infl__free(ctx, A.nv);
    infl__free(ctx, A.next);
    infl__free(ctx, A.last);
    infl__free(ctx, A.head);
    infl__free(ctx, A.elen);
    infl__free(ctx, A.degree);
    infl__free(ctx, A.hhead);
    return st;
}
