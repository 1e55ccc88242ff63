#pragma once
// (Private to apathy::photo.) The edited face's re-render blended into its photo.
#include "apathy/image.hpp"
#include "apathy/photo_texture.hpp"
#include "scratch_pool.hpp"

namespace apathy::photo_detail {

/// Poisson blending inside the window: the re-render's gradients, the photo's colours at the
/// border of where the face moved, what the face uncovered filled from around it. Occluders hold
/// the face behind them (the caller puts them back on top). Into `out` (its pixels reused when it
/// has the photo's size); its buffers come from `pool`.
void gradient_blend(const PhotoRender& render, const Image& photo, ScratchPool& pool, Image& out);

/// The older blend: the re-render over the photo through how much the face moved, feathered by
/// two box blurs of radius `feather`, zero where the edited face does not cover.
Image alpha_blend(const PhotoRender& render, const Image& photo, int feather);

}  // namespace apathy::photo_detail
