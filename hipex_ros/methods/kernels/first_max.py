"""
The largest value of a row and its first index, as numpy's argmax, at a fraction of the cost.

numpy's `values.argmax()` and integration/extremes.py `row_max` take the first of equal
largest values.  Here the row is cut in chunks of CHUNK values, whose maxima are taken in
eight independent running maxima (the compiler keeps them in registers: no loop-carried
wait), then the first index equal to the largest value is searched from the start of the
first chunk that holds it.  Rows are NaN-free (sin theta and Cp of finite inputs).
"""

import numpy as np

from hipex_ros.methods.kernels import njit

#: Values per chunk (a multiple of 8).
CHUNK = 64


@njit(error_model="numpy", fastmath={"nnan", "ninf", "nsz"})
def first_max(values):
    """
    (largest of values (n,), its first index), as values.argmax(); (-inf, 0) if n = 0.

    The value returned is values[index] (a -0.0 stays -0.0, as numpy's row_max).
    """
    n = values.shape[0]
    full = n - n % CHUNK
    best, where = -np.inf, 0
    for c0 in range(0, full, CHUNK):
        t0 = t1 = t2 = t3 = t4 = t5 = t6 = t7 = -np.inf
        for i in range(c0, c0 + CHUNK, 8):
            t0 = max(t0, values[i])
            t1 = max(t1, values[i + 1])
            t2 = max(t2, values[i + 2])
            t3 = max(t3, values[i + 3])
            t4 = max(t4, values[i + 4])
            t5 = max(t5, values[i + 5])
            t6 = max(t6, values[i + 6])
            t7 = max(t7, values[i + 7])
        top = max(max(max(t0, t1), max(t2, t3)), max(max(t4, t5), max(t6, t7)))
        if top > best:
            best, where = top, c0
    for i in range(full, n):  # the last, partial chunk
        if values[i] > best:
            best, where = values[i], i
    for i in range(where, n):
        if values[i] == best:
            return values[i], i
    return best, 0
