/* The one numba helper the compiled kernel calls on its normal path: reshape without a copy.
 * Written for this project (the kernel only reshapes contiguous arrays): the reshape succeeds
 * when the old array is contiguous in the requested order, and the new strides are the
 * contiguous ones of the new shape. Returns 1 on success, 0 otherwise (numba then raises,
 * which the stubs turn into a no-op: never reached by the kernel). Hidden: not exported. */
#include <stddef.h>

typedef long long npy_intp_t;

__attribute__((visibility("hidden")))
int numba_attempt_nocopy_reshape(npy_intp_t nd, const npy_intp_t *dims, const npy_intp_t *strides,
                                 npy_intp_t newnd, const npy_intp_t *newdims,
                                 npy_intp_t *newstrides, npy_intp_t itemsize, int is_f_order) {
    npy_intp_t k, expect = itemsize;
    if (!is_f_order) {
        for (k = nd - 1; k >= 0; k--) {
            if (dims[k] != 1 && strides[k] != expect) return 0;
            expect *= dims[k];
        }
        expect = itemsize;
        for (k = newnd - 1; k >= 0; k--) {
            newstrides[k] = expect;
            expect *= newdims[k];
        }
    } else {
        for (k = 0; k < nd; k++) {
            if (dims[k] != 1 && strides[k] != expect) return 0;
            expect *= dims[k];
        }
        expect = itemsize;
        for (k = 0; k < newnd; k++) {
            newstrides[k] = expect;
            expect *= newdims[k];
        }
    }
    return 1;
}
