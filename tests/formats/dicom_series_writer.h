// SPDX-License-Identifier: BSD-3-Clause
// Small DICOM CT series written by GDCM itself (gdcm::ImageWriter), for the DICOM reader's tests
// and isorender's: one int16 file per slice, in the order and with the geometry a test asks for.
#pragma once

#include <gdcmAttribute.h>
#include <gdcmImageWriter.h>
#include <gdcmTrace.h>

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace isoplane_test {

struct DicomSliceSpec {
    std::vector<int16_t> pixels;                  // cols * rows, row by row
    size_t cols = 0, rows = 0;
    std::array<double, 3> position{0, 0, 0};      // ImagePositionPatient (LPS, mm)
    std::array<double, 6> orientation{1, 0, 0, 0, 1, 0};  // ImageOrientationPatient: row, column
    std::array<double, 2> spacing{1, 1};          // along a row (between columns), along a column
    double slope = 1, intercept = 0;              // RescaleSlope, RescaleIntercept
    std::string series_uid = "1.2.826.0.1.3680043.2.1125.1.1";
    int instance = 1;
};

// Writes one CT Image Storage file; throws when GDCM cannot.
inline void writeDicomSlice(const std::string& path, const DicomSliceSpec& s) {
    gdcm::Trace::WarningOff();  // it notes defaults it fills in on stderr
    gdcm::ImageWriter w;
    gdcm::Image& im = w.GetImage();
    im.SetNumberOfDimensions(2);
    im.SetDimension(0, unsigned(s.cols));
    im.SetDimension(1, unsigned(s.rows));
    im.SetPixelFormat(gdcm::PixelFormat(gdcm::PixelFormat::INT16));
    im.SetPhotometricInterpretation(gdcm::PhotometricInterpretation::MONOCHROME2);
    for (unsigned a = 0; a < 3; ++a) im.SetOrigin(a, s.position[a]);
    im.SetDirectionCosines(s.orientation.data());
    im.SetSpacing(0, s.spacing[0]);
    im.SetSpacing(1, s.spacing[1]);
    im.SetSlope(s.slope);
    im.SetIntercept(s.intercept);
    gdcm::DataElement pixels(gdcm::Tag(0x7fe0, 0x0010));
    pixels.SetByteValue(reinterpret_cast<const char*>(s.pixels.data()), uint32_t(s.pixels.size() * 2));
    im.SetDataElement(pixels);
    gdcm::DataSet& ds = w.GetFile().GetDataSet();
    // CT Image Storage, whose modules hold the position, orientation, spacing and rescale.
    gdcm::Attribute<0x0008, 0x0016> sop_class;
    sop_class.SetValue("1.2.840.10008.5.1.4.1.1.2");
    ds.Replace(sop_class.GetAsDataElement());
    gdcm::Attribute<0x0008, 0x0060> modality;
    modality.SetValue("CT");
    ds.Replace(modality.GetAsDataElement());
    gdcm::Attribute<0x0020, 0x000e> series;
    series.SetValue(s.series_uid);
    ds.Replace(series.GetAsDataElement());
    gdcm::Attribute<0x0020, 0x0013> instance;
    instance.SetValue(s.instance);
    ds.Replace(instance.GetAsDataElement());
    w.SetFileName(path.c_str());
    if (!w.Write()) throw std::runtime_error("GDCM could not write " + path);
}

// The slices of an int16 volume (x fastest) stacked along the column x row normal from
// `first_position`, `slice_step` apart, written as folder/NAME where NAME comes from name_of(k)
// for slice k (tests shuffle the names so that file order is not slice order).
template <class NameOf>
std::vector<std::string> writeDicomSeries(const std::string& folder, const std::vector<int16_t>& volume,
                                          std::array<size_t, 3> dims, DicomSliceSpec spec, double slice_step,
                                          NameOf name_of) {
    const std::array<double, 3> row{spec.orientation[0], spec.orientation[1], spec.orientation[2]};
    const std::array<double, 3> col{spec.orientation[3], spec.orientation[4], spec.orientation[5]};
    const std::array<double, 3> normal{row[1] * col[2] - row[2] * col[1], row[2] * col[0] - row[0] * col[2],
                                       row[0] * col[1] - row[1] * col[0]};
    const std::array<double, 3> first = spec.position;
    std::vector<std::string> files;
    spec.cols = dims[0], spec.rows = dims[1];
    for (size_t k = 0; k < dims[2]; ++k) {
        spec.pixels.assign(volume.begin() + long(k * dims[0] * dims[1]), volume.begin() + long((k + 1) * dims[0] * dims[1]));
        for (int a = 0; a < 3; ++a) spec.position[a] = first[a] + double(k) * slice_step * normal[a];
        spec.instance = int(k) + 1;
        files.push_back(folder + "/" + name_of(k));
        writeDicomSlice(files.back(), spec);
    }
    return files;
}

}  // namespace isoplane_test
