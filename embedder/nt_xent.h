// NT-Xent (SimCLR's normalised-temperature cross-entropy, an InfoNCE loss) over a batch of
// B anchors and their B positives, with its gradient. Chosen over CURL's bilinear form with a
// momentum key encoder: no second encoder to keep, the same contrastive signal (each crop must
// pick its partner among 2B - 1 candidates), and a closed-form gradient.
//   u_i = z_i / |z_i|,  s_ij = u_i . u_j / tau
//   loss = mean_i [ -s_{i,pos(i)} + log sum_{j != i} exp s_ij ],  pos(i) = i +- B
// z is D x 2B: columns 0..B-1 anchors, B..2B-1 their positives in the same order.
#pragma once

#include "core/nn/mlp.h"

namespace clrvis {

// Returns the loss and writes dL/dz (D x 2B). `top1` (optional) gets the fraction of rows whose
// most similar other column is their positive.
template <typename S>
double NtXentLoss(const nn::MatX<S>& z, double temperature, nn::MatX<S>* d_z,
                  double* top1 = nullptr);

}  // namespace clrvis
