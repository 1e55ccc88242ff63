// Embedding apathy: train a star-shaped model on the built-in real-face cohort, read each
// person's face at the point of apathy, and make one new expression, through the installed
// umbrella header and the apathy::core target alone.
//
//   embed [OUT.obj [OUT.png]]   prints what it found; exits 1 when the model misses the cohort's
//   truth. OUT.png: the new face's vertices seen from the front, written and read back.
#include <apathy/apathy.hpp>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>

int main(int argc, char** argv) try {
    // 20 persons x the 25 BU-3DFE expressions, drawn from the built-in ICT-FaceKit derivative with
    // recorded parameters: each person's true apathy shape is known.
    const apathy::IctCohort cohort = apathy::builtin_cohort(20);
    // Ranks chosen by cross-validation (apathy::report), as `apathy train` chooses them.
    const apathy::Model model = apathy::train_cross_validated(cohort.data, {}, apathy::CrossValidate::ranks).model;
    std::printf("trained on %d persons x %d expressions, %d vertices: ranks %d x %d\n", cohort.data.person_count(),
                cohort.data.expression_count(), cohort.data.vertex_count(), model.person_rank(), model.expression_rank());

    // The estimated apathy face against the truth, relative to how far the neutral face is from it.
    double worst = 0, sum = 0;
    for (int p = 0; p < model.person_count(); ++p) {
        const Eigen::VectorXd estimate = model.synthesize(model.person_coefficients(p), model.apathy_coefficients());
        const Eigen::VectorXd truth = cohort.apathy_shape(p);
        const Eigen::VectorXd neutral = cohort.data.shape(p, model.neutral_index());
        const double ratio = (estimate - truth).norm() / (neutral - truth).norm();
        worst = std::max(worst, ratio);
        sum += ratio;
    }
    const double mean = sum / model.person_count();
    std::printf("apathy error / neutral distance: mean %.3f, worst person %.3f\n", mean, worst);

    // A new expression on the star: happiness at strength 2.5, between the training levels 2 and 3.
    const Eigen::VectorXd u3 = model.emotion_coefficients("happiness", 2.5);
    const std::string read_back = apathy::classify_by_star(apathy::read_face(model, model.person_coefficients(0), u3));
    std::printf("happiness at 2.5 reads back as %s\n", read_back.c_str());
    if (argc > 1) {
        apathy::write_obj(argv[1], model.synthesize(model.person_coefficients(0), u3), model.faces, apathy::Existing::replace);
        std::printf("wrote %s\n", argv[1]);
    }
    if (argc > 2) {
        const Eigen::VectorXd face = model.synthesize(model.person_coefficients(0), u3);
        const Eigen::Map<const Eigen::Matrix3Xd> vertices(face.data(), 3, face.size() / 3);
        const Eigen::Vector3d low = vertices.rowwise().minCoeff(), high = vertices.rowwise().maxCoeff();
        const double extent = std::max(high.x() - low.x(), high.y() - low.y());
        apathy::Image image;
        image.width = image.height = 128;
        image.rgba.assign(128 * 128 * 4, 255);
        for (Eigen::Index v = 0; v < vertices.cols(); ++v) {
            const int x = static_cast<int>(127 * (vertices(0, v) - low.x()) / extent);
            const int y = static_cast<int>(127 * (high.y() - vertices(1, v)) / extent);
            for (int c = 0; c < 3; ++c)
                image.rgba[(static_cast<size_t>(y) * 128 + static_cast<size_t>(x)) * 4 + static_cast<size_t>(c)] = 40;
        }
        apathy::write_png(image, argv[2], apathy::Existing::replace);
        if (apathy::read_image(argv[2]).rgba != image.rgba) throw std::runtime_error(std::string(argv[2]) + " did not read back");
        std::printf("wrote %s\n", argv[2]);
    }
    return mean <= 0.25 && read_back == "happiness" ? 0 : 1;
} catch (const std::exception& e) {
    std::fprintf(stderr, "embed: %s\n", e.what());
    return 2;
}
