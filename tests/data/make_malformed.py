# One-off generator of the malformed-input corpus (tests/data/malformed/<case>/): each case is
# the valid minimal data dir with exactly one defect, plus expect.txt.
import os, shutil, hashlib

ROOT = os.path.dirname(os.path.abspath(__file__))
BASE = {
 'manifest.yaml': 'dataset: minimal\nsource: {kind: synthetic, generator: none, seed: 1}\nspecies:\n  - {id: alpha, name: Alpha test, strain: none}\n',
 'calibration.csv': 'droplet,time_s,weight_nN,deflection_um\nd1,0,900,94.7\nd1,10,800,84.2\nd1,20,700,73.7\n',
 'alpha/bending.csv': 'filament,measurement,direction,speed_um_s,span_um,deflection_um,pipette_deflection_um\n'
   'b01,m1,push,5,80,0.0,0.0\nb01,m1,push,5,80,1.0,1.4\nb01,m1,push,5,80,2.0,2.8\n'
   'b01,m1,retract,5,80,2.0,2.8\nb01,m1,retract,5,80,1.0,1.4\nb01,m1,retract,5,80,0.0,0.0\n',
 'alpha/buckling.csv': 'event,filament,length_um,velocity_um_s,buckled,obstacle\n'
   'c1,f1,120.5,1.8,0,v\nc2,f1,120.5,1.7,1,v\nc3,f2,250.0,2.1,1,v\nc4,f3,80.0,1.2,0,v\n',
 'alpha/contours.csv': 'event,frame,time_s,point,x_um,y_um\n'
   'c3,0,0.0,0,0.0,0.0\nc3,0,0.0,1,4.0,0.1\nc3,0,0.0,2,8.0,0.3\nc3,1,1.0,0,0.5,0.0\nc3,1,1.0,1,4.4,0.6\n',
 'alpha/lengths.csv': 'filament,length_um\nn1,150.0\nn2,90.5\nn3,300.0\n',
}

def replace_line(text, line_no, new):
    lines = text.split('\n')
    lines[line_no - 1] = new
    return '\n'.join(lines)

def edit(rel, fn):
    return lambda files: files.__setitem__(rel, fn(files[rel]))

def setline(rel, n, new):
    return edit(rel, lambda t: replace_line(t, n, new))

def delete(rel):
    return lambda files: files.pop(rel)

def checksum_mismatch(files):
    files['manifest.yaml'] += 'checksums: {alpha/buckling.csv: "sha256:%s"}\n' % hashlib.sha256(b'other').hexdigest()

B, K, C, L, CAL = 'alpha/buckling.csv', 'alpha/bending.csv', 'alpha/contours.csv', 'alpha/lengths.csv', 'calibration.csv'
CASES = {
 'missing_column': (setline(B, 1, 'event,filament,length_um,velocity_um_s,buckled'), None),
 'extra_column': (setline(L, 1, 'filament,length_um,notes'), None),
 'duplicate_column': (setline(L, 1, 'filament,length_um,length_um'), None),
 'non_numeric_length': (setline(B, 3, 'c2,f1,abc,1.7,1,v'), "alpha/buckling.csv:3: column 'length_um': expected a positive number, got \"abc\""),
 'negative_length': (setline(B, 4, 'c3,f2,-3,2.1,1,v'), "alpha/buckling.csv:4: column 'length_um': expected a positive number, got \"-3\""),
 'zero_span': (setline(K, 2, 'b01,m1,push,5,0,0.0,0.0'), "alpha/bending.csv:2: column 'span_um': expected a positive number, got \"0\""),
 'negative_speed': (setline(K, 5, 'b01,m1,retract,-5,80,2.0,2.8'), "alpha/bending.csv:5: column 'speed_um_s': expected a positive number, got \"-5\""),
 'nan_deflection': (setline(K, 3, 'b01,m1,push,5,80,NaN,1.4'), "alpha/bending.csv:3: column 'deflection_um': expected a finite number, got \"NaN\""),
 'inf_velocity': (setline(B, 2, 'c1,f1,120.5,inf,0,v'), "alpha/buckling.csv:2: column 'velocity_um_s': expected a positive number, got \"inf\""),
 'buckled_two': (setline(B, 5, 'c4,f3,80.0,1.2,2,v'), "alpha/buckling.csv:5: column 'buckled': expected 0 or 1, got \"2\""),
 'buckled_word': (setline(B, 3, 'c2,f1,120.5,1.7,yes,v'), "alpha/buckling.csv:3: column 'buckled': expected 0 or 1, got \"yes\""),
 'bad_direction': (setline(K, 4, 'b01,m1,pull,5,80,2.0,2.8'), "alpha/bending.csv:4: column 'direction': expected push or retract, got \"pull\""),
 'duplicate_event': (setline(B, 5, 'c2,f3,80.0,1.2,0,v'), "alpha/buckling.csv:5: column 'event': duplicate id \"c2\" (first on line 3)"),
 'contour_gap': (setline(C, 4, 'c3,0,0.0,3,8.0,0.3'), "alpha/contours.csv:4: column 'point': points of event \"c3\" frame 0 must run 0,1,2,"),
 'contour_not_from_zero': (setline(C, 5, 'c3,1,1.0,1,0.5,0.0'), "alpha/contours.csv:5: column 'point'"),
 'contour_unknown_event': (setline(C, 2, 'c9,0,0.0,0,0.0,0.0'), "alpha/contours.csv:2: column 'event': event \"c9\" is not in"),
 'contour_negative_frame': (setline(C, 6, 'c3,-1,1.0,1,4.4,0.6'), "alpha/contours.csv:6: column 'frame': expected a non-negative integer, got \"-1\""),
 'checksum_mismatch': (checksum_mismatch, "alpha/buckling.csv: checksum mismatch"),
 'species_folder_missing': (lambda f: f.__setitem__('manifest.yaml', f['manifest.yaml'] + '  - {id: beta, name: Beta test}\n'), 'manifest.yaml:5: species "beta": folder'),
 'ragged_row': (setline(B, 3, 'c2,f1,120.5,1.7,1,v,extra'), "alpha/buckling.csv:3: expected 6 fields, found 7"),
 'empty_cell': (setline(B, 3, 'c2,f1,,1.7,1,v'), "alpha/buckling.csv:3: column 'length_um': empty value"),
 'blank_line': (setline(B, 3, ''), "alpha/buckling.csv:3: empty line"),
 'missing_bending_file': (delete(K), "alpha/bending.csv: file not found (it is required)"),
 'header_only_buckling': (lambda f: f.__setitem__(B, 'event,filament,length_um,velocity_um_s,buckled,obstacle\n'), "alpha/buckling.csv:2: no data rows"),
 'empty_buckling_file': (lambda f: f.__setitem__(B, ''), "alpha/buckling.csv: empty file"),
 'manifest_unknown_key': (lambda f: f.__setitem__('manifest.yaml', f['manifest.yaml'].replace('dataset: minimal\n', 'dataset: minimal\ncolour: blue\n')), None),
 'manifest_bad_species_id': (lambda f: f.__setitem__('manifest.yaml', f['manifest.yaml'].replace('id: alpha', 'id: ../alpha')), 'manifest.yaml:4: species id "../alpha" must start'),
 'calibration_negative_weight': (setline(CAL, 3, 'd1,10,-800,84.2'), "calibration.csv:3: column 'weight_nN': expected a positive number, got \"-800\""),
 'calibration_negative_time': (setline(CAL, 2, 'd1,-1,900,94.7'), "calibration.csv:2: column 'time_s': expected a non-negative number, got \"-1\""),
 'lengths_zero': (setline(L, 2, 'n1,0'), "alpha/lengths.csv:2: column 'length_um': expected a positive number, got \"0\""),
 'lengths_duplicate': (setline(L, 4, 'n1,300.0'), "alpha/lengths.csv:4: column 'filament': duplicate id \"n1\" (first on line 2)"),
 'bending_flat_ramp': (lambda f: f.__setitem__(K, '\n'.join(f[K].split('\n')[:4] + ['b01,m1,retract,5,80,1.0,1.4', ''])), 'alpha/bending.csv:5: ramp filament "b01" measurement "m1" retract needs at least two frames'),
 'span_changes_in_ramp': (setline(K, 3, 'b01,m1,push,5,45,1.0,1.4'), "alpha/bending.csv:3: column 'span_um': span changes within a ramp"),
 'quoted_field': (setline(B, 2, 'c1,f1,"120.5",1.8,0,v'), "alpha/buckling.csv:2: quoted fields are not supported"),
}
# Header defects: the expectation names line 1 and the column.
HEADER = {
 'missing_column': "alpha/buckling.csv:1: column 'obstacle': missing column",
 'extra_column': "alpha/lengths.csv:1: column 'notes': unexpected column",
 'duplicate_column': "alpha/lengths.csv:1: column 'length_um': column appears twice",
 'manifest_unknown_key': "manifest.yaml:2: unknown field `colour`",
}

def write(dirpath, files):
    if os.path.exists(dirpath):
        shutil.rmtree(dirpath)
    for rel, text in files.items():
        p = os.path.join(dirpath, rel)
        os.makedirs(os.path.dirname(p), exist_ok=True)
        with open(p, 'w') as fh:
            fh.write(text)

write(os.path.join(ROOT, 'valid_minimal'), BASE)
for name, (change, expect) in CASES.items():
    files = dict(BASE)
    change(files)
    files['expect.txt'] = (expect or HEADER[name]) + '\n'
    write(os.path.join(ROOT, 'malformed', name), files)
print(len(CASES), 'cases')
