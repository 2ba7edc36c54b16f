// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvCPUSegmentBatch.h
 * @brief  A ray's segments integrated in batches, their pieces four at a time, for the CPU
 *         ray caster's plain volume (GL-free, private).
 *
 * The walk hands each segment (its scalars and length) to Add; every Batch segments, and at
 * the ray's end (Flush), the batch is integrated:
 *
 * 1. Each segment split at the TF's nodes (ForEachPiece), its pieces queued with a mark on the
 *    last one of a segment.
 * 2. The queued pieces integrated four at a time (IntegratePieces4: the four pieces' psi
 *    quadratures as four vectors, one per node).
 * 3. The pieces composited in order behind the ray's colour; after a segment's last piece the
 *    ray stops once its opacity reached the termination threshold.
 *
 * The colour is IntegrateAndComposite's per segment with the termination test after each
 * segment that integrated something, bit for bit: the same pieces, integrated with the same
 * float operations, composited in the same order up to the same segment. The walk may have
 * gone up to Batch - 1 segments further, and up to three pieces past the last composited one
 * were integrated for nothing. The Constant mode has no pieces: its segments are composited
 * one by one.
 */
#ifndef tvCPUSegmentBatch_h
#define tvCPUSegmentBatch_h

#include "tvCPUSegmentIntegration.h"

#include <algorithm>

namespace tv
{
namespace cpu
{
class SegmentBatch
{
public:
  static constexpr int Batch = 16;         // segments
  static constexpr int QueueCapacity = 64; // pieces (a multiple of 4)

  /// acc: the ray's colour (premultiplied, front to back); stop: the termination threshold.
  SegmentBatch(const TransferFunction& tf, int mode, float stop, Float4& acc)
    : TF(tf)
    , Mode(mode)
    , Table(mode == integration::PartialPreIntegrated)
    , Stop(stop)
    , Acc(acc)
  {
  }

  /// The segment s0 -> s1 of length `length` queued; true once the ray is opaque (the batch
  /// was full and integrated).
  TV_CPU_INLINE bool Add(float s0, float s1, float length)
  {
    this->Segments[this->NumSegments++] = { s0, s1, length };
    return this->NumSegments == Batch && this->Flush();
  }

  /// The queued segments integrated and composited, the batch emptied; true once the ray is
  /// opaque.
  bool Flush()
  {
    const int pending = this->NumSegments;
    this->NumSegments = 0;
    if (this->Mode == integration::Constant)
    {
      for (int k = 0; k < pending; ++k)
      {
        const Segment& g = this->Segments[k];
        if (IntegrateAndComposite(
              this->TF, this->Mode, g.S0, g.S1, g.Length, this->Acc, this->Hint) &&
          this->Acc[3] >= this->Stop)
        {
          return true;
        }
      }
      return false;
    }
    bool opaque = false;
    for (int k = 0; k < pending && !opaque; ++k)
    {
      const Segment& g = this->Segments[k];
      if (!Integrable(this->TF, g.S0, g.S1, g.Length))
      {
        continue; // nothing to integrate
      }
      const bool any = ForEachPiece(this->TF, g.S0, g.S1, g.Length, this->Hint,
        [&](Float4 f, Float4 b, float pieceLength)
        {
          if (opaque)
          {
            return;
          }
          if (this->NumPieces == QueueCapacity && this->Drain())
          {
            opaque = true; // a segment of many pieces filled the queue
            return;
          }
          this->Front[this->NumPieces] = f;
          this->Back[this->NumPieces] = b;
          this->TauFront[this->NumPieces] = f[3];
          this->TauBack[this->NumPieces] = b[3];
          this->Length[this->NumPieces] = pieceLength;
          this->Last[this->NumPieces++] = false;
        });
      if (any && !opaque)
      {
        this->Last[this->NumPieces - 1] = true;
      }
    }
    opaque = opaque || this->Drain();
    this->NumPieces = 0;
    return opaque;
  }

private:
  struct Segment
  {
    float S0, S1, Length;
  };

  /// The queued pieces integrated and composited; true once the ray is opaque. The queue is
  /// emptied.
  bool Drain()
  {
    const int n = this->NumPieces;
    this->NumPieces = 0;
    for (int k = n; k < n + 3; ++k)
    {
      this->Front[k] = this->Back[k] = Splat(0.0f); // the last group's unused lanes
      this->TauFront[k] = this->TauBack[k] = this->Length[k] = 0.0f;
    }
    for (int g = 0; g < n; g += 4)
    {
      Float4 out[4];
      IntegratePieces4(this->TF, this->Table, this->Front + g, this->Back + g,
        Load4(this->TauFront + g), Load4(this->TauBack + g), Load4(this->Length + g), out);
      for (int l = 0; l < 4 && g + l < n; ++l)
      {
        Composite(this->Acc, out[l]);
        if (this->Last[g + l] && this->Acc[3] >= this->Stop)
        {
          return true;
        }
      }
    }
    return false;
  }

  const TransferFunction& TF;
  const int Mode;
  const bool Table;
  const float Stop;
  Float4& Acc;
  int Hint = -2; // the TF interval of the last segment's end
  Segment Segments[Batch];
  int NumSegments = 0;
  // The queued pieces (and three more: the last group's unused lanes).
  Float4 Front[QueueCapacity + 3], Back[QueueCapacity + 3];
  float TauFront[QueueCapacity + 3], TauBack[QueueCapacity + 3], Length[QueueCapacity + 3];
  bool Last[QueueCapacity];
  int NumPieces = 0;
};
} // namespace cpu
} // namespace tv

#endif
