#pragma once
// Image files in and out. Every writer encodes the whole file in memory, then hands it to
// WriteFileAtomically (output_file.h: a regular file is replaced atomically, a device or FIFO
// is streamed to, "-" is standard output). All failures throw InputError naming the file.

#include <adaptrace/util/image.h>
#include <adaptrace/util/output_file.h>  // CheckWritable, for the callers

#include <filesystem>

namespace adaptrace {

// 8-bit sRGB PNG of the linear colours (clamped to [0, 1], sRGB transfer curve).
void WritePng(const std::filesystem::path& path, const Image& image);
// Linear float (32-bit) RGB OpenEXR, with every layer of the image as an extra channel.
void WriteExr(const std::filesystem::path& path, const Image& image);

// Reads a PNG back into linear values (inverse sRGB curve). No layers.
Image ReadPng(const std::filesystem::path& path);
// Reads an EXR written by WriteExr (R, G, B and any extra channels as layers).
Image ReadExr(const std::filesystem::path& path);
// PNG or EXR, chosen by extension (.png / .exr, any case).
Image ReadImage(const std::filesystem::path& path);

// The sRGB transfer curve and its inverse, per channel.
float LinearToSrgb(float linear);
float SrgbToLinear(float encoded);
// Linear value -> 8-bit sRGB code, as WritePng stores it.
uint8_t ToSrgb8(float linear);

}  // namespace adaptrace
