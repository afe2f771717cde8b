// SPDX-License-Identifier: MIT
#pragma once
/// polyvol::render — the polygon-based direct volume renderer (depends on mesh/ only).
/// - TransferFunction: piecewise-linear colour and extinction over one field; polyvol's
///   JSON and ParaView's colour map JSON; control_point_values() for decimation buckets.
/// - Camera, CameraFrame, orbit_camera(), parse_image_size(): orthographic and perspective.
/// - integrate_segment() and friends: exact emission-absorption over a linear segment;
///   XrayRamp and xray_segment() for x-ray images.
/// - Renderer: per-frame projection, culling, tile binning, rasterisation, per-pixel sort,
///   front-to-back compositing of one or several overlapping grids; decimation masks per
///   grid; opaque walls (block_wall_faces) and Surface meshes; FrameStats.
/// - XrayErrorMetric: the paper's image-based error (16 hemisphere views, x-ray ramps, MSE
///   over pixels not black in both, PSNR, SSIM); compare_xray(), hemisphere_view_directions().
/// - Image, XrayImage, xray_normalisation(), rms_difference(); write_png(), write_pfm(),
///   write_xray() (temporary file renamed into place).
#include "polyvol/render/camera.hpp"
#include "polyvol/render/image.hpp"
#include "polyvol/render/image_io.hpp"
#include "polyvol/render/renderer.hpp"
#include "polyvol/render/segment_integration.hpp"
#include "polyvol/render/transfer_function.hpp"
#include "polyvol/render/walls.hpp"
#include "polyvol/render/xray_error.hpp"
