// Every engine header in one translation unit (engine_all_headers.h is made by
// CMake from engine/**/*.h), its class templates explicitly instantiated for
// the types the engine uses and its inline functions all emitted
// (-fkeep-inline-functions), so that the binary checks see code that no
// engine library happens to instantiate.
#include "engine_all_headers.h"

namespace hpe {

template class Fixed<15, int16_t>;
template class Fixed<8, int16_t>;
template class Fixed<31, int32_t>;
template class Fixed<16, int32_t>;
template class Fixed<32, int64_t>;
template class ImageView<uint8_t>;
template class ImageView<const uint8_t>;
template class ImageView<int16_t>;
template class ImageView<const int16_t>;
template class ImageView<uint16_t>;
template class ImageView<int32_t>;
template class ImageView<Rgb888>;
template class ImageView<const Rgb888>;
template class StaticImage<uint8_t, 64, 48>;
template class StaticImage<int16_t, 64, 48>;
template class StaticVector<int32_t, 16>;
template class StaticVector<Rect, 8>;
template class RingBuffer<int32_t, 8>;
template class RingBuffer<int64_t, 4>;

template int8_t SaturateCast<int8_t>(int64_t);
template uint8_t SaturateCast<uint8_t>(int64_t);
template int16_t SaturateCast<int16_t>(int64_t);
template uint16_t SaturateCast<uint16_t>(int64_t);
template int32_t SaturateCast<int32_t>(int64_t);
template uint32_t SaturateCast<uint32_t>(int64_t);
template int32_t Clamp<int32_t>(int32_t, int32_t, int32_t);
template int64_t Clamp<int64_t>(int64_t, int64_t, int64_t);
template int32_t Min<int32_t>(int32_t, int32_t);
template int32_t Max<int32_t>(int32_t, int32_t);
template bool SameSize<const uint8_t, int16_t>(const ImageView<const uint8_t>&, const ImageView<int16_t>&);

}  // namespace hpe
