/* linalg — symbolic Cholesky kernels: elimination tree (Liu, with ancestor path
   compression), depth-first postorder, and column counts of L by the
   Gilbert–Ng–Peyton skeleton / least-common-ancestor method (as described in
   Davis, "Direct Methods for Sparse Linear Systems", SIAM 2006, §4.5). */
#include "sparse.h"

void infl__chol_etree(int32_t n, const int64_t *cptr, const int32_t *crow, int32_t *parent,
                      int32_t *ancestor) {
    int32_t k, i, next;
    int64_t p;
    for (k = 0; k < n; k++) {
        parent[k] = -1;
        ancestor[k] = -1;
        for (p = cptr[k]; p < cptr[k + 1]; p++) {
            /* walk from i up to the root of its current subtree, compressing to k */
            for (i = crow[p]; i != -1 && i < k; i = next) {
                next = ancestor[i];
                ancestor[i] = k;
                if (next == -1) parent[i] = k;
            }
        }
    }
}

void infl__chol_postorder(int32_t n, const int32_t *parent, int32_t *post, int32_t *work) {
    int32_t *head = work, *next = work + n, *stack = work + 2 * n;
    int32_t j, k = 0;
    for (j = 0; j < n; j++) head[j] = -1;
    for (j = n - 1; j >= 0; j--) { /* reverse so that each child list is increasing */
        if (parent[j] == -1) continue;
        next[j] = head[parent[j]];
        head[parent[j]] = j;
    }
    for (j = 0; j < n; j++) {
        int32_t top = 0;
        if (parent[j] != -1) continue;
        stack[0] = j;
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
    }
}

/* Is j a leaf of the row subtree of i?  Returns the least common ancestor of j
   and the previous leaf (jleaf = 2), i itself for the first leaf (jleaf = 1),
   or -1 (jleaf = 0). Labels are postorder indices. */
static int32_t infl__chol_leaf(int32_t i, int32_t j, const int32_t *first, int32_t *maxfirst, int32_t *prevleaf,
                               int32_t *ancestor, int *jleaf) {
    int32_t q, s, sparent, jprev;
    *jleaf = 0;
    if (i <= j || first[j] <= maxfirst[i]) return -1;
    maxfirst[i] = first[j];
    jprev = prevleaf[i];
    prevleaf[i] = j;
    *jleaf = (jprev == -1) ? 1 : 2;
    if (*jleaf == 1) return i;
    for (q = jprev; q != ancestor[q]; q = ancestor[q]) {}
    for (s = jprev; s != q; s = sparent) {
        sparent = ancestor[s];
        ancestor[s] = q;
    }
    return q;
}

void infl__chol_colcounts(int32_t n, const int64_t *lptr, const int32_t *lrow, const int32_t *parent,
                          int32_t *count, int32_t *work) {
    int32_t *first = work, *maxfirst = work + n, *prevleaf = work + 2 * n, *ancestor = work + 3 * n;
    int32_t j, i, q;
    int64_t p;
    int jleaf;
    for (j = 0; j < n; j++) {
        first[j] = -1;
        maxfirst[j] = -1;
        prevleaf[j] = -1;
        ancestor[j] = j;
    }
    /* first[j]: smallest (postorder) descendant of j; count starts as delta */
    for (j = 0; j < n; j++) {
        int32_t a;
        count[j] = (first[j] == -1) ? 1 : 0;
        for (a = j; a != -1 && first[a] == -1; a = parent[a]) first[a] = j;
    }
    for (j = 0; j < n; j++) {
        if (parent[j] != -1) count[parent[j]]--;
        for (p = lptr[j]; p < lptr[j + 1]; p++) {
            i = lrow[p];
            q = infl__chol_leaf(i, j, first, maxfirst, prevleaf, ancestor, &jleaf);
            if (jleaf >= 1) count[j]++;
            if (jleaf == 2) count[q]--;
        }
        if (parent[j] != -1) ancestor[j] = parent[j];
    }
    for (j = 0; j < n; j++)
        if (parent[j] != -1) count[parent[j]] += count[j];
}
