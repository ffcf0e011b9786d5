<PHONEME time="0.5" textgrid="reversed-word.TextGrid"/>
