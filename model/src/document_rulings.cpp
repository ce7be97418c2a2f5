// The Document's edits of the rulings mode (MATH.md §1.9): a key frame designed by its rulings,
// a ruling turned, the number of ruling control points; and what keeps a design's form when the
// fold or the crease is edited.
#include <QCoreApplication>

#include "commands/key_frame_commands.h"
#include "commands/motion_commands.h"
#include "commands/undo_macro.h"
#include "rotafold/error.h"
#include "rotafold/model/document.h"
#include "rotafold/ruling_edit.h"

namespace rotafold::model {

namespace {

void checkKeyIndex(const Document& document, int keyIndex) {
    if (keyIndex < 0 || keyIndex >= document.keyFrameCount()) {
        throw InvalidInputError("there is no key frame " + std::to_string(keyIndex));
    }
}

QString handleText(const RulingHandle& handle) {
    return QString::fromStdString(describeHandle(handle));
}

}  // namespace

RulingParameters Document::keyFrameRulings(int keyIndex) const {
    checkKeyIndex(*this, keyIndex);
    const KeyFrame& key = m_project.keyFrames[keyIndex];
    const int count = key.rulings ? static_cast<int>(key.rulings->leftAngle.size())
                                  : m_project.rulingControlCount();
    return rulingsOfFold(editBuilder().pattern(), key.fold, count,
                         m_project.flatLimitDirection(keyIndex));
}

RulingParameters Document::currentRulings() const {
    const int key = currentKeyFrame();
    if (key >= 0) {
        return keyFrameRulings(key);
    }
    const FrameState& state = currentFrameResult().state;
    return rulingsOfFold(editBuilder().pattern(), state.fold, m_project.rulingControlCount(),
                         state.flatLimitDirection);
}

RulingFit Document::setKeyFrameRulings(int keyIndex, const RulingParameters& design,
                                       const std::optional<RulingHandle>& emphasised) {
    checkKeyIndex(*this, keyIndex);
    RulingFitOptions options;
    options.emphasised = emphasised;
    const KeyFrame& key = m_project.keyFrames[keyIndex];
    // The edit builder is the one the ruling edit would make, unless the outline is discretised
    // more finely for editing.
    const SegmentBuilder& builder = editBuilder();
    const RulingEdit edit =
        builder.pattern().curveSegments() == CreasePattern::kDefaultCurveSegments
            ? designFrameByRulings(m_project, key.frame, design, builder, options)
            : designFrameByRulings(m_project, key.frame, design, m_project.editSampling, options);
    Project candidate = m_project;
    applyRulingEdit(candidate, edit);
    candidate.validateMotion();
    if (edit.key == key) {
        return edit.fit;
    }
    const QString text =
        emphasised ? tr("Turn %1 of key frame %2").arg(handleText(*emphasised)).arg(key.frame)
                   : tr("Set the rulings of key frame %1").arg(key.frame);
    push(std::make_unique<KeyFrameDesignCommand>(*this, keyIndex, edit.key, m_gesture, text));
    return edit.fit;
}

RulingFit Document::setRuling(int keyIndex, const RulingHandle& handle, double radians) {
    checkKeyIndex(*this, keyIndex);
    const KeyFrame& key = m_project.keyFrames[keyIndex];
    RulingParameters design = key.rulings ? *key.rulings : keyFrameRulings(keyIndex);
    const int count = static_cast<int>(design.leftAngle.size());
    if (handle.index < 0 || handle.index >= count) {
        throw InvalidInputError("there is no " + describeHandle(handle) + " (the design has " +
                                std::to_string(count) + " ruling control points)");
    }
    (handle.side == Side::Left ? design.leftAngle : design.rightAngle)[handle.index] = radians;
    return setKeyFrameRulings(keyIndex, design, handle);
}

void Document::clearKeyFrameRulings(int keyIndex) {
    checkKeyIndex(*this, keyIndex);
    KeyFrame key = m_project.keyFrames[keyIndex];
    if (!key.rulings) {
        return;
    }
    key.rulings.reset();
    push(std::make_unique<KeyFrameDesignCommand>(
        *this, keyIndex, key, m_gesture,
        tr("Design key frame %1 by fold angle and torsion").arg(key.frame)));
}

void Document::setRulingControlPoints(int count) {
    if (count < 0 || count > kMaxRulingControlPoints) {
        throw InvalidInputError("the number of ruling control points must be between 1 and " +
                                std::to_string(kMaxRulingControlPoints) +
                                " (or 0 for the default)");
    }
    if (count == m_project.rulingControlPoints) {
        return;
    }
    Project candidate = m_project;
    candidate.rulingControlPoints = count;
    const int points = candidate.rulingControlCount();
    // Every design resampled to the new count (its curves through the old handles) and fitted.
    std::vector<std::pair<int, KeyFrame>> designs;
    const CreasePattern& pattern = editBuilder().pattern();
    for (int k = 0; k < keyFrameCount(); ++k) {
        const KeyFrame& key = m_project.keyFrames[k];
        if (!key.rulings || static_cast<int>(key.rulings->leftAngle.size()) == points) {
            continue;
        }
        KeyFrame next = key;
        next.rulings = resampleRulings(*key.rulings, points);
        try {
            next.fold = fitFoldToRulings(pattern, *next.rulings, key.fold).fold;
        } catch (const Error& error) {
            throw GeometryError("key frame " + std::to_string(k) + " ('" + key.name +
                                "') is designed by its rulings, and with " +
                                std::to_string(points) + " ruling control points " + error.what());
        }
        designs.emplace_back(k, std::move(next));
    }
    candidate.validateMotion();
    const UndoMacro macro(m_undoStack, tr("Use %1 ruling control points").arg(points));
    push(std::make_unique<RulingControlPointsCommand>(
        *this, count, tr("Use %1 ruling control points").arg(points)));
    for (const auto& [index, key] : designs) {
        push(std::make_unique<KeyFrameDesignCommand>(
            *this, index, key, 0, tr("Resample the rulings of key frame %1").arg(key.frame)));
    }
}

bool Document::pushFoldKeepingDesign(int keyIndex, const FoldParameters& fold,
                                     const QString& text) {
    const KeyFrame& key = m_project.keyFrames[keyIndex];
    if (!key.rulings) {
        return false;
    }
    fold.validate();
    KeyFrame next = key;
    next.fold = fold;
    // The rulings follow the fold; the form stays (MATH.md §1.9).
    next.rulings = rulingsOfFold(editBuilder().pattern(), fold,
                                 static_cast<int>(key.rulings->leftAngle.size()));
    try {
        validateRulingDesign(*next.rulings);
    } catch (const InvalidInputError& error) {
        throw InvalidInputError("key frame " + std::to_string(key.frame) +
                                " is designed by its rulings, and with this fold " + error.what() +
                                " (switch it to the fold form to edit it freely)");
    }
    if (next == key) {
        return true;
    }
    Project candidate = m_project;
    candidate.keyFrames[keyIndex] = next;
    candidate.validateMotion();
    push(std::make_unique<KeyFrameDesignCommand>(*this, keyIndex, next, m_gesture, text));
    return true;
}

std::vector<std::pair<int, KeyFrame>> Document::refittedDesigns(const Project& candidate) const {
    std::vector<std::pair<int, KeyFrame>> designs;
    // The candidate's pattern as the ruling fit makes it: the checked builder's when that is the
    // one (the pattern edit made it just now; its crease length is root-found).
    const CreasePattern* pattern = nullptr;
    std::optional<CreasePattern> made;
    for (int k = 0; k < static_cast<int>(candidate.keyFrames.size()); ++k) {
        const KeyFrame& key = candidate.keyFrames[k];
        if (!key.rulings) {
            continue;
        }
        if (!pattern) {
            if (m_checkedBuilder && m_checkedBuilder->pattern().spec() == candidate.pattern &&
                m_checkedBuilder->pattern().curveSegments() ==
                    CreasePattern::kDefaultCurveSegments) {
                pattern = &m_checkedBuilder->pattern();
            } else {
                pattern = &made.emplace(candidate.pattern);
            }
        }
        KeyFrame next = key;
        try {
            next.fold = fitFoldToRulings(*pattern, *key.rulings, key.fold).fold;
        } catch (const Error& error) {
            throw GeometryError("key frame " + std::to_string(k) + " ('" + key.name +
                                "') is designed by its rulings, and with this crease " +
                                error.what());
        }
        if (!(next == key)) {
            designs.emplace_back(k, std::move(next));
        }
    }
    return designs;
}

}  // namespace rotafold::model
