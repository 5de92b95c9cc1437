// Placeholder; replaced by the ephemeris implementation shortly.
namespace lnss {}
