// Keeps the accel library non-empty while its parts are added; holds no code of its own.
namespace volcast::accel {}
