#include "hal/camera/frame_source.h"

namespace hpe::hal {

const char* CameraStatusName(CameraStatus s) {
  switch (s) {
    case CameraStatus::kOk: return "ok";
    case CameraStatus::kInvalidArgument: return "invalid_argument";
    case CameraStatus::kNotOpen: return "not_open";
    case CameraStatus::kNotStarted: return "not_started";
    case CameraStatus::kNoDevice: return "no_device";
    case CameraStatus::kAccessDenied: return "access_denied";
    case CameraStatus::kUnsupported: return "unsupported";
    case CameraStatus::kNegotiationFailed: return "negotiation_failed";
    case CameraStatus::kTimeout: return "timeout";
    case CameraStatus::kDisconnected: return "disconnected";
    case CameraStatus::kIoError: return "io_error";
    case CameraStatus::kEndOfStream: return "end_of_stream";
  }
  return "unknown";
}

bool BuffersFit(const StereoFrameBuffers& out, StreamFormat f) {
  return out.left.IsValid() && out.right.IsValid() && out.left.width() == f.width && out.left.height() == f.height &&
         SameSize(out.left, out.right) && (out.colour.empty() || SameSize(out.colour, out.left));
}

}  // namespace hpe::hal
