// A time series cut into the chunks of its HDF5 dataset and passed through the dataset's
// filters (byte shuffle, then deflate), so that a worker thread can do the compression and the
// single writer only stores the bytes (H5Dwrite_chunk). The stored file is the same as if
// HDF5 had filtered the data itself: any HDF5 reader decodes it with the filters the dataset
// declares.
//
// Shuffle (HDF5's H5Z_FILTER_SHUFFLE, element size 8): byte j of sample i goes to position
// j*n + i, n samples per chunk. Deflate (H5Z_FILTER_DEFLATE): zlib's compress2 stream.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/sim/run_result.hpp"

namespace tkasim::study {

// Samples per chunk of a series dataset and the deflate level of its filter.
inline constexpr std::size_t kSeriesChunkSamples = 16384;
inline constexpr int kSeriesGzipLevel = 1;

// The chunks of one series, in order; the last is zero-padded to a whole chunk as HDF5 stores
// edge chunks. A series of n samples has ceil(n / chunk) chunks of min(n, kSeriesChunkSamples).
struct EncodedSeries {
  std::size_t chunk_samples = 1;
  std::vector<std::vector<std::uint8_t>> chunks;
};

// Encodes every sample of `values`; deterministic (the same values give the same bytes).
EncodedSeries encodeSeries(const std::vector<double>& values);
// One EncodedSeries per channel, in channel order.
std::vector<EncodedSeries> encodeChannels(const std::vector<Channel>& channels);

}  // namespace tkasim::study
