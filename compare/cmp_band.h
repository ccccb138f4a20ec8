/* cmp_band.h: the silhouette band the image passes leave out (private to
 * compare/).
 *
 *   rl_cmp_band_merge(band, pov_band)   band |= the pixels of pov_band that
 *       lie within one pixel (8-neighbourhood) of band.  Why: POV-Ray's
 *       own band is needed where its silhouette runs a pixel beside the
 *       solver's, but a band drawn around any pixel POV-Ray alone shows
 *       would hide every isolated doctored pixel (a miss in place of a
 *       clear hit is its own one-pixel silhouette).  Same sizes required.
 */
#ifndef RL_CMP_BAND_H
#define RL_CMP_BAND_H

#include "rl_mask.h"

void rl_cmp_band_merge(rl_mask *band, const rl_mask *pov_band);

#endif
