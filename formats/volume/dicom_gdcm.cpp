// SPDX-License-Identifier: BSD-3-Clause
// The GDCM side of the DICOM reader (dicom_slice.h): one slice file's facts through
// gdcm::ImageReader. Built as a shared module that dicom.cpp loads on the first DICOM file; the
// checks and messages stay in dicom.cpp.
#include "formats/volume/dicom_slice.h"

#include <gdcmAttribute.h>
#include <gdcmImageReader.h>
#include <gdcmTrace.h>

#include <exception>

namespace isoplane {
namespace {

bool scalarTypeOf(const gdcm::PixelFormat& pf, ScalarType* out) {
    switch (pf.GetScalarType()) {
        case gdcm::PixelFormat::UINT8: *out = ScalarType::UInt8; return true;
        case gdcm::PixelFormat::INT8: *out = ScalarType::Int8; return true;
        case gdcm::PixelFormat::UINT12:  // GDCM unpacks 12-bit samples to 16 bits
        case gdcm::PixelFormat::UINT16: *out = ScalarType::UInt16; return true;
        case gdcm::PixelFormat::INT12:
        case gdcm::PixelFormat::INT16: *out = ScalarType::Int16; return true;
        case gdcm::PixelFormat::UINT32: *out = ScalarType::UInt32; return true;
        case gdcm::PixelFormat::INT32: *out = ScalarType::Int32; return true;
        case gdcm::PixelFormat::FLOAT32: *out = ScalarType::Float32; return true;
        case gdcm::PixelFormat::FLOAT64: *out = ScalarType::Float64; return true;
        default: return false;
    }
}

using Stop = DicomSliceFacts::Stop;

Stop gatherFacts(const char* file, DicomSliceFacts& s) {
    // GDCM's warnings go to stderr; the reader's own messages name what matters.
    gdcm::Trace::WarningOff();
    gdcm::Trace::DebugOff();
    gdcm::ImageReader reader;
    reader.SetFileName(file);
    if (!reader.Read()) return Stop::Unreadable;
    const gdcm::DataSet& ds = reader.GetFile().GetDataSet();
    const gdcm::Image& im = reader.GetImage();
    if (!ds.FindDataElement(gdcm::Tag(0x0020, 0x000e))) return Stop::NoSeriesUid;
    if (!ds.FindDataElement(gdcm::Tag(0x0020, 0x0032)) || !ds.FindDataElement(gdcm::Tag(0x0020, 0x0037)))
        return Stop::NoPlacement;
    gdcm::Attribute<0x0020, 0x000e> uid;
    uid.SetFromDataSet(ds);
    s.series_uid = uid.GetValue();
    while (!s.series_uid.empty() && (s.series_uid.back() == ' ' || s.series_uid.back() == '\0')) s.series_uid.pop_back();
    if (im.GetNumberOfDimensions() > 2 && im.GetDimension(2) != 1) return Stop::MultiFrame;
    const gdcm::PixelFormat& pf = im.GetPixelFormat();
    s.samples_per_pixel = pf.GetSamplesPerPixel();
    if (s.samples_per_pixel != 1) return Stop::SamplesPerPixel;
    s.gdcm_type = pf.GetScalarTypeAsString();
    if (!scalarTypeOf(pf, &s.type)) return Stop::PixelType;
    s.cols = im.GetDimension(0), s.rows = im.GetDimension(1);
    for (int a = 0; a < 3; ++a) {
        s.position[size_t(a)] = im.GetOrigin(a);
        s.row_dir[size_t(a)] = im.GetDirectionCosines(a);
        s.col_dir[size_t(a)] = im.GetDirectionCosines(3 + a);
    }
    s.spacing_i = im.GetSpacing(0), s.spacing_j = im.GetSpacing(1);
    s.slope = im.GetSlope(), s.intercept = im.GetIntercept();
    s.buffer_bytes = im.GetBufferLength();
    s.pixels.resize(size_t(s.buffer_bytes));
    return im.GetBuffer(s.pixels.data()) ? Stop::None : Stop::Undecodable;
}

}  // namespace
}  // namespace isoplane

extern "C" __attribute__((visibility("default"))) bool isoplane_read_dicom_slice(
    const char* file, isoplane::DicomSliceFacts* facts, std::string* problem) {
    try {
        facts->stop = isoplane::gatherFacts(file, *facts);
        return true;
    } catch (const std::exception& e) {
        *problem = e.what();
    } catch (...) {
        *problem = "GDCM failed with an unknown exception";
    }
    return false;
}
