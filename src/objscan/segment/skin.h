// Hand colour: skin in normalised rg chromaticity (r = R / (R + G + B),
// g = G / (R + G + B): brightness and shading cancel), after Soriano et al.
// 2003, "Adaptive skin color modeling using the skin locus for selecting
// training pixels" (Pattern Recognition 36(3)). The skin locus (their two
// quadratic bounds on g(r), the near-white disc left out) admits what any
// skin under common light can be; the model is then trained per scan on
// the admitted pixels of the arm that enters from the image border
// (segmenter.h), as a Gaussian in rg about which a Mahalanobis distance
// decides.
// A glove mode replaces the locus by a disc about the glove's chromaticity.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "objscan/core/image.h"

namespace objscan::segment {

// Chromaticity of a colour; nullopt where it is too dark to say (R+G+B < 45).
struct Chroma {
  float r = 0.0f, g = 0.0f;
};
inline std::optional<Chroma> chroma_of(const Rgb8& c) {
  const int sum = c.r + c.g + c.b;
  if (sum < 45) return std::nullopt;
  const float inv = 1.0f / static_cast<float>(sum);
  return Chroma{static_cast<float>(c.r) * inv, static_cast<float>(c.g) * inv};
}

// The skin locus of Soriano et al. 2003 (eq. 3-5 there), and skin's
// R > G > B (Kovac et al. 2003), which leaves out the bluish near-greys the
// locus admits.
inline bool in_skin_locus(const Chroma& c) {
  if (c.r < 0.2f || c.r > 0.6f) return false;
  if (c.r < c.g + 0.02f || c.g < 1.0f - c.r - c.g) return false;
  const float upper = -1.3767f * c.r * c.r + 1.0743f * c.r + 0.1452f;
  const float lower = -0.776f * c.r * c.r + 0.5601f * c.r + 0.1766f;
  const float dr = c.r - 0.33f, dg = c.g - 0.33f;
  return c.g < upper && c.g > lower && dr * dr + dg * dg > 0.0004f;
}

class HandColorModel {
 public:
  // Bare hands: the skin locus until trained.
  static HandColorModel skin();
  // A glove of this colour: chromaticities within radius of its own.
  static HandColorModel glove(const Rgb8& color, float radius = 0.05f);

  // The colour could be a hand's (locus or glove disc): a training candidate.
  bool admits(const Rgb8& c) const;
  // Adds one admitted pixel to the training set (others are ignored).
  void train(const Rgb8& c);
  // Ends training: the hands' chromaticities as a Gaussian (mean and
  // covariance of the training pixels); a colour is a hand's within
  // max_sigmas of it (Mahalanobis). Needs min_samples pixels, else the
  // model stays the locus (or disc) alone.
  void finish_training(std::size_t min_samples = 2000, double max_sigmas = 3.0);
  bool trained() const { return trained_; }
  std::size_t samples() const { return n_; }
  Chroma mean() const;

  // A hand's colour: admitted, and (once trained) near the trained mean.
  bool is_hand(const Rgb8& c) const;

 private:
  std::optional<Chroma> glove_;
  float glove_radius_ = 0.05f;
  double n_ = 0, sr_ = 0, sg_ = 0, srr_ = 0, srg_ = 0, sgg_ = 0;  // training sums
  float mr_ = 0, mg_ = 0, irr_ = 0, irg_ = 0, igg_ = 0;           // mean and inverse covariance
  float max_d2_ = 9.0f;
  bool trained_ = false;
};

}  // namespace objscan::segment
