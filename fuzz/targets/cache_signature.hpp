#pragma once
// The source signature the cache target's seeds are written with and read against.
inline constexpr const char* kFuzzSignature = R"([["manifest.csv",40,1],["a.obj",50,2]])";
