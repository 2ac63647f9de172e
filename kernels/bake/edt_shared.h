#ifndef TRIVIEW_EDT_SHARED_H
#define TRIVIEW_EDT_SHARED_H
/* Shared by kernels/bake/edt.cl and bake/edt.cpp: valid OpenCL C 1.2 and C++. */

/* Squared distance and feature index of a pixel when the mask has no site at all. */
#define TRIVIEW_EDT_NO_SITE (-1)

/* Largest side of a mask. Squared distances and the separator numerator,
 * u^2 - i^2 + g(u)^2 - g(i)^2 <= 2 * 16383^2, then fit in a signed 32-bit integer. */
#define TRIVIEW_EDT_MAX_SIDE 16384

#endif
