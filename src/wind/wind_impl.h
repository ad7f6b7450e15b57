/* wind_impl.h — private to src/wind/ (never included elsewhere). */
#ifndef BTW_WIND_IMPL_H
#define BTW_WIND_IMPL_H

#include "wind.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
/* The checkpoint pieces of btw_wind_save (wind.h). */
int wind_deck_save(btw_ctx *ctx, const btw_wind_deck *d, FILE *f);
int wind_deck_restore(btw_ctx *ctx, btw_wind_deck *d, FILE *f);
int wind_field_save(btw_ctx *ctx, const btw_wind_field *wf, FILE *f);
int wind_field_restore(btw_ctx *ctx, btw_wind_field *wf, FILE *f);

#endif

double wind_length_scale(const btw_wind_params *p, int c);

/* Every point's full-period series of component c, in point order, as float
 * (the stored field when whole, regenerated when windowed).  cb returns 0 to
 * go on.  Allocates its work buffers once. */
typedef int (*wind_series_cb)(void *ud, int c, size_t j, const float *series, size_t n);
int wind_field_foreach(btw_ctx *ctx, const btw_wind_field *f, wind_series_cb cb, void *ud);

/* The checkpoint pieces of btw_wind_save (wind.h). */
int wind_deck_save(btw_ctx *ctx, const btw_wind_deck *d, FILE *f);
int wind_deck_restore(btw_ctx *ctx, btw_wind_deck *d, FILE *f);
int wind_field_save(btw_ctx *ctx, const btw_wind_field *wf, FILE *f);
int wind_field_restore(btw_ctx *ctx, btw_wind_field *wf, FILE *f);

#endif
