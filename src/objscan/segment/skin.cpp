#include "objscan/segment/skin.h"

#include <algorithm>

namespace objscan::segment {

HandColorModel HandColorModel::skin() { return {}; }

HandColorModel HandColorModel::glove(const Rgb8& color, float radius) {
  HandColorModel m;
  m.glove_ = chroma_of(color).value_or(Chroma{1.0f / 3.0f, 1.0f / 3.0f});
  m.glove_radius_ = radius;
  return m;
}

bool HandColorModel::admits(const Rgb8& c) const {
  const auto ch = chroma_of(c);
  if (!ch) return false;
  if (!glove_) return in_skin_locus(*ch);
  const float dr = ch->r - glove_->r, dg = ch->g - glove_->g;
  return dr * dr + dg * dg < glove_radius_ * glove_radius_;
}

void HandColorModel::train(const Rgb8& c) {
  if (trained_ || !admits(c)) return;
  const Chroma ch = *chroma_of(c);
  n_ += 1.0;
  sr_ += ch.r, sg_ += ch.g;
  srr_ += ch.r * ch.r, srg_ += ch.r * ch.g, sgg_ += ch.g * ch.g;
}

void HandColorModel::finish_training(std::size_t min_samples, double max_sigmas) {
  if (trained_ || n_ < static_cast<double>(min_samples)) return;
  const double mr = sr_ / n_, mg = sg_ / n_;
  // Covariance, floored so that a flat-coloured glove still admits its noise.
  const double floor = 1e-5;
  const double crr = srr_ / n_ - mr * mr + floor, cgg = sgg_ / n_ - mg * mg + floor, crg = srg_ / n_ - mr * mg;
  const double det = crr * cgg - crg * crg;
  if (!(det > 0.0)) return;
  mr_ = static_cast<float>(mr), mg_ = static_cast<float>(mg);
  irr_ = static_cast<float>(cgg / det), igg_ = static_cast<float>(crr / det), irg_ = static_cast<float>(-crg / det);
  max_d2_ = static_cast<float>(max_sigmas * max_sigmas);
  trained_ = true;
}

Chroma HandColorModel::mean() const { return {mr_, mg_}; }

bool HandColorModel::is_hand(const Rgb8& c) const {
  if (!admits(c)) return false;
  if (!trained_) return true;
  const Chroma ch = *chroma_of(c);
  const float dr = ch.r - mr_, dg = ch.g - mg_;
  return dr * dr * irr_ + 2.0f * dr * dg * irg_ + dg * dg * igg_ < max_d2_;
}

}  // namespace objscan::segment
